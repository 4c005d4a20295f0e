#pragma once
// A timed sequence of sensor poses, T_frame_sensor, as in TUM text files
// (`t x y z qx qy qz qw`, the format evo and most SLAM tools use).

#include <Eigen/Geometry>
#include <vector>

namespace adit {

struct TimedPose3 {
  double t = 0;  ///< seconds
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

struct Trajectory {
  std::vector<TimedPose3> poses;  ///< in time order
  bool empty() const { return poses.empty(); }
  std::size_t size() const { return poses.size(); }
};

}  // namespace adit
