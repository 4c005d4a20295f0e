#pragma once
// Loop closure between keyframes: candidates by the GICP-SLAM rule (close in space on the
// current pose estimate, far apart along the path), each verified by coarse-to-fine
// point-to-plane ICP between the two keyframes' submaps (a few neighbouring keyframes
// merged) and gated on fitness, RMSE and the size of the correction; the information of
// an accepted loop is the ICP's over its RMSE squared. Rejections keep their reason.
// Place recognition (place_recognition.hpp) proposes more candidates and verifies them
// with the same ICP and gates (refine_loop) from a global registration's guess.

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "adit/registration/information.hpp"
#include "adit/registration/types.hpp"
#include "adit/slam/keyframes.hpp"

namespace adit::slam {

struct LoopClosureConfig {
  double min_path_m = 30.0;          ///< along the path between the two keyframes
  double max_distance_m = 12.0;      ///< m, in space between the two (current estimate)
  std::size_t stride = 2;            ///< test every n-th keyframe for a loop
  std::size_t submap_keyframes = 3;  ///< neighbours on each side merged into a submap
  double submap_voxel_m = 0.2;       ///< m
  std::vector<double> icp_distances_m = {3.0, 1.5, 0.6, 0.3};  ///< coarse to fine
  double normal_radius_m = 0.8;                                ///< m
  double min_fitness = 0.5;         ///< of source points within the last distance
  double max_rmse_m = 0.15;         ///< m
  double max_correction_m = 10.0;   ///< m, ICP result against the initial guess
  double information_scale = 0.05;  ///< inflation of the ICP's information (correlated errors)
  int num_threads = 2;
};

/// Where a loop candidate came from.
enum class LoopSource { distance_rule, place_recognition };
const char* loop_source_name(LoopSource source);  ///< "distance_rule", "place_recognition"

struct LoopCandidate {
  std::size_t from = 0, to = 0;  ///< keyframe indices, from < to
  double path_gap_m = 0;         ///< along the path
  double distance_m = 0;         ///< in space, at the estimate used
  LoopSource source = LoopSource::distance_rule;
  double descriptor_distance = 0;  ///< place recognition only: descriptor L2 distance
};

struct LoopResult {
  LoopCandidate candidate;
  bool accepted = false;
  std::string reason;  ///< why it was rejected (empty when accepted)
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();  ///< measured by ICP
  registration::Matrix6d information = registration::Matrix6d::Zero();
  double fitness = 0, rmse_m = 0;
  double correction_m = 0;     ///< |ICP - current estimate| translation (m)
  double min_eigenvalue = 0;   ///< normalised information's smallest eigenvalue
  bool degenerate = false;     ///< some direction weak (kept, weakly constrained)
  double ambiguity_ratio = 0;  ///< place recognition only: global registration's 2nd / 1st
};

/// Candidates for keyframes `to` >= first_to (every stride-th), the nearest older keyframe
/// satisfying the rule for each; `T_world_kf` the current estimate, one per keyframe.
std::vector<LoopCandidate> loop_candidates(const std::vector<Keyframe>& keyframes,
                                           const std::vector<Eigen::Isometry3d>& T_world_kf,
                                           const LoopClosureConfig& config = {});

/// A rejection reason: printf-style `fmt` with two numbers.
std::string loop_reason(const char* fmt, double a, double b);

/// Keyframes `center` +- config.submap_keyframes merged into the frame of `center` at the
/// poses `T_world_kf`, one point per config.submap_voxel_m voxel. Throws
/// std::invalid_argument when `center` or the pose count is wrong.
registration::Points submap(const std::vector<Keyframe>& keyframes,
                            const std::vector<Eigen::Isometry3d>& T_world_kf, std::size_t center,
                            const LoopClosureConfig& config = {});

/// Coarse-to-fine point-to-plane ICP of `source` (the `to` submap) onto `target` (the
/// `from` submap) from `T_from_to_init`, gated on fitness, RMSE and information (not on
/// the correction, which is set against the initial guess for the caller to gate).
LoopResult refine_loop(const registration::Points& target, const registration::Points& source,
                       const LoopCandidate& candidate, const Eigen::Isometry3d& T_from_to_init,
                       const LoopClosureConfig& config = {});

/// Verifies one candidate by ICP from the current estimate's relative pose (refine_loop),
/// and gates the correction against that guess.
LoopResult verify_loop(const std::vector<Keyframe>& keyframes,
                       const std::vector<Eigen::Isometry3d>& T_world_kf,
                       const LoopCandidate& candidate, const LoopClosureConfig& config = {});

}  // namespace adit::slam
