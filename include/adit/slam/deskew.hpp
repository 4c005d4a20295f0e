#pragma once
// Deskewing: a spinning LiDAR's frame is recorded while the sensor moves, each point in the
// sensor frame at its own time. Given the sensor's motion over the frame as a constant body
// twist (angular rate w, rad/s, and linear velocity v, m/s, both in the sensor frame), each
// point is moved into the sensor frame at the reference time t_ref:
//   p_ref = exp((t_i - t_ref) [w, v]) p_i   (SE(3) exponential, first-order in rotation-
//   translation coupling is kept exactly).

#include <Eigen/Geometry>
#include <vector>

#include "adit/slam/imu.hpp"

namespace adit::slam {

struct Twist {
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  ///< rad/s, sensor frame
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   ///< m/s, sensor frame
};

/// SE(3) exponential of dt * twist (the sensor pose at t_ref + dt in the sensor frame at t_ref).
Eigen::Isometry3d twist_exp(const Twist& twist, double dt);

/// The constant twist that takes T_a to T_b in `dt` seconds (T_b = T_a exp(dt twist)).
Twist twist_between(const Eigen::Isometry3d& T_a, const Eigen::Isometry3d& T_b, double dt);

/// Deskews `points` (sensor frame at `times`, s) to `t_ref`. Throws std::invalid_argument
/// when the sizes differ.
std::vector<Eigen::Vector3d> deskew(const std::vector<Eigen::Vector3d>& points,
                                    const std::vector<double>& times, double t_ref,
                                    const Twist& twist);

/// Deskews with the orientation the gyro tracked over the sweep (`track`, which must span
/// the points' times and t_ref) and a constant linear velocity `linear` (m/s, sensor frame
/// at t_ref): p_ref = R(t_ref)^-1 R(t_i) p_i + (t_i - t_ref) linear. Unlike a constant twist
/// this follows vibration within the sweep. Throws std::invalid_argument when the sizes
/// differ or the track is empty.
std::vector<Eigen::Vector3d> deskew(const std::vector<Eigen::Vector3d>& points,
                                    const std::vector<double>& times, double t_ref,
                                    const RotationTrack& track, const Eigen::Vector3d& linear);

}  // namespace adit::slam
