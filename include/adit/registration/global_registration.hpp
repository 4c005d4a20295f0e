#pragma once
// Global registration, the seed paper's pipeline: downsample -> oriented normals -> FPFH ->
// feature correspondences -> RANSAC (best few distinct hypotheses) -> ICP on finer points.
//
// The target (map) side is prepared once (prepare_cloud with build_feature_index) and
// reused for any number of queries; register_prepared is const on both inputs and
// re-entrant. Stage times are measured with steady_clock and returned, never printed.
//
// Defaults are the mine defaults (Baek et al.: 0.5 m feature voxels, 1 m normals, 2.5 m
// FPFH, 2.5 m RANSAC inlier distance; 0.2 m ICP voxels, 0.5 m max correspondence).
// Outdoor scans (spinning LiDAR, sparse at range) want coarser features, e.g. 0.5 m voxels
// with 1.5 m normals and 3 m FPFH: see tests/registration/test_real_pairs.cpp.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "adit/registration/downsample.hpp"
#include "adit/registration/feature_matching.hpp"
#include "adit/registration/fpfh.hpp"
#include "adit/registration/icp.hpp"
#include "adit/registration/normals.hpp"
#include "adit/registration/point_index.hpp"
#include "adit/registration/ransac.hpp"
#include "adit/registration/types.hpp"

namespace adit::registration {

struct GlobalRegistrationConfig {
  DownsampleConfig feature_downsample;  ///< default 0.5 m voxels, isolated points removed
  NormalConfig feature_normals;         ///< default 1 m radius
  FpfhConfig fpfh;                      ///< default 2.5 m radius
  FeatureIndexConfig feature_index;
  MatchConfig match;
  /// In a drift of constant curvature and grade, slides along the drift are
  /// near-symmetries: they collect as many correspondence inliers as the truth and, having
  /// more overlap, a higher fitness at 0.5 m. So the stopping rule gets a floor, samples with
  /// a quarter of the best inlier count are still validated, and many hypotheses are kept.
  /// Measured on the synthetic drift (test_global_registration): with the RANSAC defaults
  /// (N from the best inlier ratio: ~2,000 samples) 12-13 of 40 trials succeeded; with the
  /// 100k floor but the half-of-best gate the true pose was missing from the hypotheses in
  /// 7 of the first 22 trials; with both, in 1 of 40, ranked 6th to 28th by fitness.
  RansacConfig ransac = [] {
    RansacConfig c;
    c.min_iterations = 100'000;
    c.candidate_ratio = 0.25;
    c.num_hypotheses = 32;
    return c;
  }();
  DownsampleConfig icp_downsample = [] {
    DownsampleConfig c;
    c.voxel_size = 0.2f;
    return c;
  }();
  NormalConfig icp_normals = [] {
    NormalConfig c;
    c.radius = 0.5f;
    c.max_neighbors = 30;
    return c;
  }();
  InteriorConfig interior;  ///< normal orientation when a cloud has no viewpoints
  /// Screening: every RANSAC hypothesis is aligned by a short ICP on the feature-scale points
  /// (cheap: a few thousand points), at `screen_distance` then `screen_fine_distance` (m);
  /// hypotheses that converge together count once, and the rest are ranked by
  /// `screen_plane_distance` (m) support before the fine stage. Slides converge into a few
  /// basins, so the truth reaches the fine stage even when RANSAC ranked it 28th.
  double screen_distance = 1.5;
  double screen_fine_distance = 0.6;
  int screen_iterations = 15;
  double screen_plane_distance = 0.1;
  /// Distinct screened poses refined by ICP on the ICP-scale points (best first).
  int refine_hypotheses = 8;
  IcpConfig icp = [] {
    IcpConfig c;
    c.max_iterations = 50;
    return c;
  }();
  /// The best candidate is polished by a robust ICP (Cauchy kernel of this width, m; 0 =
  /// none) of up to `polish_iterations`: with partial overlap, the unweighted ICP's 0.5 m
  /// correspondences at the overlap's edges bias the pose by a few centimetres along the
  /// drift (measured 2-6 cm on the synthetic drift with 2 cm noise; 1 cm after the polish).
  /// Ranking is done before it: the robust kernel also forgives a slide its misfits.
  double polish_kernel_scale = 0.05;
  int polish_iterations = 100;
  /// Final ranking: share of the source's ICP points whose nearest target point (within the
  /// ICP distance) lies within this point-to-plane distance (m; ~2.5 sigma of the noise).
  /// NOTES.md: near the noise level the geometry separates the truth from look-alikes.
  double score_plane_distance = 0.05;
  int num_threads = 1;  ///< for RANSAC, ICP, matching and FPFH
};

/// Seconds spent in each stage.
struct StageTimes {
  double downsample = 0, normals = 0, fpfh = 0, feature_index = 0;  // per cloud preparation
  double matching = 0, ransac = 0, screening = 0, icp = 0;          // per registration
  double total = 0;
};

/// A cloud ready for registration: feature-scale points with oriented normals and FPFH,
/// ICP-scale points with oriented normals, and their search indices.
struct PreparedCloud {
  Points feature_points;
  Normals feature_normals;
  FpfhResult fpfh;
  Points icp_points;  ///< points whose normal is valid
  Normals icp_normals;
  std::unique_ptr<PointIndex> feature_point_index;  ///< over feature_points (validation)
  std::unique_ptr<PointIndex> icp_point_index;      ///< over icp_points (ICP target)
  std::unique_ptr<FeatureIndex> feature_index;      ///< over fpfh (target side only)
  StageTimes times;
};

/// Prepares `points`. Normals are oriented toward `viewpoints` (e.g. the trajectory, or
/// the sensor origin of a single scan) or, when it has no positions, toward the drift's
/// interior. Throws std::invalid_argument on empty or non-finite input.
PreparedCloud prepare_cloud(const Points& points, const Viewpoints& viewpoints,
                            bool build_feature_index, const GlobalRegistrationConfig& config);

struct RegistrationCandidate {
  RansacCandidate coarse;  ///< RANSAC's hypothesis (scores at the feature scale)
  Eigen::Isometry3d screened = Eigen::Isometry3d::Identity();  ///< after the screening ICP
  double screen_support = 0.0;  ///< share of feature points within screen_plane_distance
  IcpResult refined;            ///< ICP from it, on the ICP-scale points (the best: polished)
  double tight_fitness = 0.0;   ///< share of source points within score_plane_distance
};

struct GlobalRegistrationResult {
  /// Refined candidates, best first (tight_fitness, then ICP inlier RMSE), pairwise distinct.
  std::vector<RegistrationCandidate> candidates;
  /// tight_fitness of the second candidate / the first (0 when there is one): near 1 =
  /// ambiguous.
  double ambiguity_ratio = 0.0;
  RansacStats ransac;
  std::size_t correspondences = 0;
  StageTimes times;  ///< matching, ransac, icp, total of this call
  bool found() const { return !candidates.empty(); }
  const RegistrationCandidate& best() const { return candidates.front(); }
};

/// Registers a prepared source against a prepared target (which must have its feature
/// index). Throws std::invalid_argument when the target has none.
GlobalRegistrationResult register_prepared(const PreparedCloud& source, const PreparedCloud& target,
                                           const GlobalRegistrationConfig& config = {});

/// Convenience: prepares both clouds and registers them; times include the preparation.
GlobalRegistrationResult register_global(const Points& source, const Viewpoints& source_views,
                                         const Points& target, const Viewpoints& target_views,
                                         const GlobalRegistrationConfig& config = {});

}  // namespace adit::registration
