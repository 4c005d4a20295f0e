#pragma once
// One IMU sample as a sensor reports it: what the simulator writes and SLAM reads.

#include <Eigen/Core>

namespace adit {

struct ImuSample {
  double t = 0;                                     ///< s
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< rad/s, body frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< m/s^2 specific force, body frame
};

}  // namespace adit
