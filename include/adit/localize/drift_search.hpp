#pragma once
// Hypotheses from the map's drifts rather than from descriptors. A scan of a plain drift
// has few FPFH matches that repeat in the map (the demo's handheld iPad scans that failed:
// 0-0.2% of their nearest matches are right, against 4-6% for scans that localize), so
// RANSAC never proposes its true pose. But every scan of a drift has the drift's axis: the
// direction its surface normals avoid. Placing the scan's axis on the map's axis at places
// every few metres through the map's drifts, turned both ways and, for a 6-DoF search,
// rolled about the axis, and counting how much of the scan lands on mapped surface, gives
// candidates. A place's centre is the drift's, a handheld sensor's is not, so each of the
// best is then settled into the drift's cross-section (a climb over small shifts and
// rolls, scored against the surface's planes) before the few best are refined by ICP; the
// Localizer verifies them as it does RANSAC's.

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <vector>

#include "adit/localize/surface_cells.hpp"
#include "adit/registration/point_index.hpp"
#include "adit/registration/types.hpp"

namespace adit::localize {

/// The measurements behind these defaults: docs/calibration-history.md.
struct DriftSearchConfig {
  bool enabled = true;
  double place_spacing = 2.0;    ///< m between places along a drift
  double axis_radius = 6.0;      ///< m around a place whose surface normals give its axis
  int centre_iterations = 3;     ///< mean-shift steps from a wall point to its drift's centre
  int roll_steps = 12;           ///< 6-DoF: turns about the axis tried (gravity-aligned: none)
  int score_points = 128;        ///< scan points counted per candidate (evenly strided)
  double hit_voxel = 1.0;        ///< m, cells of mapped surface a counted point must land in
  double hit_normal_deg = 45.0;  ///< ... facing as the point's normal does, within this
  /// Best candidates settled into the cross-section (0: none): a handheld scan's true place
  /// starts outside ICP's reach, and a 6-DoF search tries `roll_steps` rolls per place.
  int settle_candidates = 1500;
  double settle_voxel = 0.5;        ///< m, cells whose planes score a settling candidate
  double settle_normal_deg = 30.0;  ///< ... counted only where they face as the point does
  double settle_step = 0.5;         ///< m, first shift along and across the drift (halved)
  double settle_roll_deg = 5.0;     ///< 6-DoF: first roll about the drift's axis (halved)
  int settle_levels = 2;            ///< step sizes tried, each half the last
  int settle_moves = 8;             ///< most moves at each step size
  int rank_points = 1024;           ///< scan points whose support ranks the settled candidates
  /// See DriftQuery::rival_of. Support here is the settled candidates' ranking support
  /// (rank_points). Between what unrelated places reach and what twin drifts reach, so a
  /// rechecked scan on a map without twins skips the refinement.
  double rival_share = 0.6;
  int max_hypotheses = 16;            ///< best distinct candidates, refined and returned
  double distinct_translation = 2.0;  ///< m; closer candidates are one
  double distinct_rotation_deg = 20.0;
  double refine_distance = 1.0;  ///< m, ICP correspondence distance from a candidate, then half
  int refine_iterations = 10;
  int num_threads = 2;
};

/// A place in a drift: the centre of the surface around it and the drift's direction there.
struct DriftAxis {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit; its sign means nothing
};

/// The axis of the surface within `radius` of `around`: the eigenvector of the normals'
/// scatter with the smallest eigenvalue. nullopt with fewer than 10 normals there.
std::optional<DriftAxis> drift_axis(const registration::Points& points,
                                    const registration::Normals& normals,
                                    const std::vector<int>& near);

/// Places every about `place_spacing` m through the map's drifts: from a start in each cell
/// of its surface, the centroid of the surface within `axis_radius` is recomputed around
/// itself `centre_iterations` times (a tube's centroid lies on its axis); places closer
/// than half the spacing are one.
std::vector<DriftAxis> drift_places(const registration::PointIndex& map,
                                    const registration::Normals& map_normals,
                                    const DriftSearchConfig& config);

/// The scan as the drift search sees it (scan frame).
struct DriftQuery {
  const registration::Points& points;  ///< coarse cloud: axis and scoring
  const registration::Normals& normals;
  const registration::Points& icp_points;  ///< thinned cloud for the refinement
  Eigen::Vector3f centroid;                ///< of `points`
  std::optional<Eigen::Vector3f> sensor;   ///< a sensor position (the middle one), if known
  /// A fit already found (T_map_scan) when the search looks for look-alikes of it: only
  /// candidates elsewhere whose support is at least DriftSearchConfig::rival_share of its
  /// own are returned.
  std::optional<Eigen::Isometry3d> rival_of;
};

/// The map as the drift search sees it (map frame), built once per map.
struct DriftMap {
  const std::vector<DriftAxis>& places;
  const registration::PointIndex& index;
  const registration::Normals& normals;
  const SurfaceCells& surface;  ///< at DriftSearchConfig::hit_voxel
  const SurfaceCells& planes;   ///< at DriftSearchConfig::settle_voxel
};

/// Poses T_map_scan that put the scan's drift onto the map's at its places, settled into
/// the cross-section and refined by ICP, best first (empty when the scan has no axis near its
/// sensor or centre).
std::vector<Eigen::Isometry3d> drift_hypotheses(const DriftQuery& scan, const DriftMap& map,
                                                bool gravity_aligned,
                                                const DriftSearchConfig& config);

}  // namespace adit::localize
