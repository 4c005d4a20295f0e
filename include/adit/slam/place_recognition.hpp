#pragma once
// Place recognition between keyframes with the engine's FPFH: a keyframe's submap (the
// loop closure's merged neighbours) is prepared for global registration, and described by
// the normalised mean and spread of its 33-bin FPFH histograms. Older keyframes far along
// the path whose descriptors are nearest become loop candidates, whatever the current pose
// estimate says, so loops are found past the distance rule's reach. Each candidate is
// verified by global registration of the two submaps (FPFH, RANSAC, ICP), then the loop
// closure's fine ICP and gates (refine_loop), and three gates for look-alike tunnels: an
// ambiguous registration (a second pose nearly as good), weak information (a straight
// drift lets the pose slide) and a pose beyond the odometry's drift bound are rejected,
// each with its reason.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "adit/registration/global_registration.hpp"
#include "adit/slam/keyframes.hpp"
#include "adit/slam/loop_closure.hpp"

namespace adit::slam {

struct PlaceRecognitionConfig {
  std::size_t stride = 3;           ///< describe every n-th keyframe
  std::size_t neighbours = 1;       ///< most similar older described keyframes per query
  double min_path_m = 30.0;         ///< m along the path between the two keyframes
  std::size_t max_candidates = 40;  ///< per call, most similar first (bounds the cost)
  /// Keyframes: a pair within this many keyframes (at both ends) of an excluded pair (the
  /// distance rule's) is the same loop and is not proposed again.
  std::size_t exclude_window = 2;
  std::size_t min_features = 200;    ///< valid FPFH descriptors a submap needs to be described
  double max_ambiguity_ratio = 0.9;  ///< second / best registration score; above: ambiguous
  /// Smallest eigenvalue of the ICP's normalised information (dimensionless, see
  /// registration/information.hpp): below it some direction is weak and the pose may slide.
  double min_eigenvalue = 0.005;
  /// Odometry drift bound: the measured pose may differ from the current estimate's relative
  /// pose by at most max_drift_m + max_drift_per_m x path gap in translation and
  /// max_drift_rad + max_drift_rad_per_m x path gap in rotation. Look-alike places (two
  /// identical bends of one loop) register well; only the drift bound tells them apart.
  double max_drift_m = 2.0;            ///< m
  double max_drift_per_m = 0.25;       ///< m per m of path gap
  double max_drift_rad = 0.1;          ///< rad
  double max_drift_rad_per_m = 0.003;  ///< rad per m of path gap (~0.17 deg/m)
  /// Candidates farther apart on the estimate than this plus the translation drift bound
  /// cannot overlap and are not proposed (m; about a submap's reach).
  double overlap_m = 10.0;
  /// Global registration of keyframe submaps: the mine defaults with fewer RANSAC samples
  /// and refined hypotheses (a submap has a few thousand feature points, not a map's 1e5);
  /// measured on the loops of test_place_recognition: true loops to 6 mm / 0.02 deg.
  registration::GlobalRegistrationConfig registration = [] {
    registration::GlobalRegistrationConfig c;
    c.ransac.min_iterations = 3'000;
    c.ransac.max_iterations = 5'000;
    c.ransac.max_validations = 100;
    c.ransac.num_hypotheses = 8;
    c.refine_hypotheses = 2;  // two: the ambiguity ratio needs a second
    c.icp.max_iterations = 20;
    c.polish_kernel_scale = 0;  // refine_loop's fine ICP follows
    c.num_threads = 2;
    return c;
  }();
};

/// Described keyframes, in increasing index order, with what verification needs.
struct PlaceDescriptors {
  std::vector<std::size_t> keyframes;                 ///< described keyframe indices
  std::vector<Eigen::VectorXf> descriptors;           ///< unit length, 66 values each
  std::vector<registration::Points> submaps;          ///< loop_closure submap() of each
  std::vector<registration::PreparedCloud> prepared;  ///< each submap, with feature index
  /// Position of `keyframe` in `keyframes`, or keyframes.size() when it is not described.
  std::size_t find(std::size_t keyframe) const;
};

/// Describes every config.stride-th keyframe with enough features (submaps at the poses
/// `T_world_kf`, merged as `loops` says). Throws std::invalid_argument when the pose count
/// is wrong or a config value is out of range.
PlaceDescriptors describe_places(const std::vector<Keyframe>& keyframes,
                                 const std::vector<Eigen::Isometry3d>& T_world_kf,
                                 const LoopClosureConfig& loops = {},
                                 const PlaceRecognitionConfig& config = {});

/// For each described keyframe, the config.neighbours described older keyframes at least
/// config.min_path_m back along the path with the nearest descriptors, skipping pairs near
/// one in `exclude` and pairs too far apart on `T_world_kf` to overlap within the drift
/// bound; at most config.max_candidates, nearest descriptors first. Source
/// place_recognition; distance_m at `T_world_kf`.
std::vector<LoopCandidate> place_candidates(const std::vector<Keyframe>& keyframes,
                                            const std::vector<Eigen::Isometry3d>& T_world_kf,
                                            const PlaceDescriptors& places,
                                            const std::vector<LoopCandidate>& exclude = {},
                                            const PlaceRecognitionConfig& config = {});

/// Verifies one candidate (both keyframes described): global registration of the `to`
/// submap onto the `from` submap, the ambiguity gate, refine_loop from the best pose, and
/// the information and drift gates. correction_m is against the relative pose on
/// `T_world_kf` (the current estimate). Throws std::invalid_argument when a keyframe of the
/// candidate is not described or has no pose.
LoopResult verify_place(const PlaceDescriptors& places,
                        const std::vector<Eigen::Isometry3d>& T_world_kf,
                        const LoopCandidate& candidate, const LoopClosureConfig& loops = {},
                        const PlaceRecognitionConfig& config = {});

}  // namespace adit::slam
