#pragma once
// RANSAC over feature correspondences with the pruning of Baek et al. (Sensors 2022):
// samples of 3 or 4 correspondences (2 with gravity known), the relative edge-length check,
// a Kabsch/Umeyama fit, the share of correspondences within the Euclidean inlier distance,
// and, only for hypotheses that pass those cheap checks, validation against the whole
// source cloud. Returns the best few *distinct* hypotheses, not just one.
//
// Deterministic: samples are drawn in fixed blocks, each from its own std::mt19937_64
// stream derived from `seed` and the block number; blocks run in rounds and are merged in
// block order, so the result depends on the input and the config, never on num_threads.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "adit/registration/point_index.hpp"
#include "adit/registration/types.hpp"

namespace adit::registration {

enum class RansacModel {
  rigid_6dof,    ///< any rotation and translation; samples of `sample_size` (3 or 4)
  gravity_4dof,  ///< both clouds z-up: x, y, z and yaw only; samples of 2
};

struct RansacConfig {
  RansacModel model = RansacModel::rigid_6dof;
  /// Correspondences per 6-DoF sample. 3 by default: with 6% true matches and 20 000
  /// samples, 3-point samples found the pose in 8 of 8 synthetic trials, 4-point ones in 5
  /// (test_ransac ThreePointSamplesBeatFourAtLowInlierRatio); N grows as 1 / w^n.
  int sample_size = 3;
  double edge_length_ratio = 0.9;  ///< epsilon: min/max of each edge pair in a sample
  /// gravity_4dof: a sample pair's height differences in source and target may differ by at
  /// most max(this, (1 - epsilon) x the longer edge) (m); negative disables the check.
  double vertical_tolerance = -1.0;
  double inlier_distance = 2.5;    ///< m, |T s - t| for a correspondence to be an inlier
  double confidence = 0.999;       ///< p in N = log(1 - p) / log(1 - w^n)
  int max_iterations = 1'000'000;  ///< cap on samples drawn
  /// Floor on samples drawn. In drifts, look-alike poses (slides along a curve) collect
  /// more correspondence inliers at 2.5 m than the truth, so N from the best inlier ratio
  /// stops too early; the global pipeline raises this.
  int min_iterations = 0;
  /// Hypotheses passing the cheap checks are refitted on their correspondence inliers (at
  /// inlier_distance, then half of it) before validation.
  /// Full-cloud validation: a source point is an inlier when a target point lies within
  /// this distance (m). Keep it tight (about the voxel size): at 2.5 m any pose that puts
  /// the scan inside some tunnel scores well.
  double validation_distance = 0.5;
  int max_validations = 1000;  ///< cap on full-cloud validations
  /// Validate on at most this many source points, every (n / cap)-th (0: all of them).
  int max_validation_points = 0;
  /// Once num_hypotheses are kept, a hypothesis is first validated on this many of those
  /// points, evenly spread (0: never); falling short of the worst kept fitness by
  /// preemptive_sigmas binomial standard errors there, it is dropped without the rest. At
  /// 4 sigmas a hypothesis as good as the worst kept is dropped in 3 of 100 000.
  int preemptive_points = 300;
  double preemptive_sigmas = 4.0;
  int min_inliers = 6;  ///< correspondence inliers needed for validation
  /// Validate only hypotheses with at least this share of the best correspondence-inlier
  /// count seen so far.
  double candidate_ratio = 0.5;
  int num_hypotheses = 5;               ///< K distinct hypotheses returned
  double distinct_translation = 1.0;    ///< m; farther apart than this = distinct
  double distinct_rotation_deg = 10.0;  ///< deg; or rotated apart by more than this
  int num_threads = 1;                  ///< worker threads; results do not depend on it
  std::uint64_t seed = 0x5eed;
};

struct RansacCandidate {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  int correspondence_inliers = 0;  ///< correspondences within inlier_distance
  double inlier_ratio = 0.0;       ///< correspondence_inliers / correspondences
  double fitness = 0.0;            ///< share of source points within validation_distance
  double rmse = 0.0;               ///< m, over the source points within validation_distance
};

struct RansacStats {
  long long iterations = 0;            ///< samples drawn
  long long required_iterations = 0;   ///< N from the best inlier ratio (capped)
  long long rejected_degenerate = 0;   ///< repeated or collinear sample
  long long rejected_edge_length = 0;  ///< failed the edge-length (gravity_4dof: or height) check
  long long rejected_inliers = 0;      ///< too few correspondence inliers
  long long duplicates = 0;            ///< close to an already validated hypothesis
  long long validations = 0;           ///< full-cloud validations run
  long long preempted = 0;             ///< ... of which stopped on their preemptive subset
};

struct RansacResult {
  std::vector<RansacCandidate> hypotheses;  ///< best first (fitness, then RMSE), pairwise distinct
  RansacStats stats;
};

/// True when a and b differ by more than the configured translation or rotation.
bool distinct(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const RansacConfig& config);

/// Runs RANSAC. `correspondences` index `source` and `target.points()`. Fewer
/// correspondences than a sample needs give an empty result. Throws std::invalid_argument
/// on out-of-range indices, non-finite points or an invalid config.
RansacResult ransac(const Points& source, const PointIndex& target,
                    const Correspondences& correspondences, const RansacConfig& config = {});

}  // namespace adit::registration
