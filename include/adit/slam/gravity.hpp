#pragma once
// Gravity priors for the pose graph from the IMU: at each keyframe the mean specific force
// over a short window, less the vehicle's own acceleration (second difference of the
// odometry positions), rotated into the keyframe frame gives the world's up there. The
// world's up (the odometry frame is the first frame's sensor frame, not levelled) is the
// mean over the first keyframes, where the odometry has not drifted yet.

#include <cstddef>
#include <vector>

#include "adit/slam/imu.hpp"
#include "adit/slam/keyframes.hpp"
#include "adit/slam/pose_graph.hpp"
#include "adit/trajectory.hpp"

namespace adit::slam {

struct GravityConfig {
  double window_s = 0.5;                ///< s, specific force averaged over t +- window/2
  double accel_step_s = 0.5;            ///< s, step of the position second difference
  double max_deviation = 0.1;           ///< |g estimate| may differ from 9.81 by this share
  std::size_t reference_keyframes = 5;  ///< keyframes that define the world's up
};

/// One prior per keyframe with enough IMU samples and a plausible gravity magnitude;
/// empty without IMU samples. `odometry`: the per-frame odometry trajectory.
std::vector<GravityPrior> gravity_priors(const std::vector<ImuSample>& imu,
                                         const Trajectory& odometry,
                                         const std::vector<Keyframe>& keyframes,
                                         const GravityConfig& config = {});

}  // namespace adit::slam
