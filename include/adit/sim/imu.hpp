#pragma once
// An IMU along a trajectory: gyro (rad/s) and accelerometer (specific force, m/s^2,
// gravity included: +9.81 on z at rest), in the sensor (body) frame, with a constant
// turn-on bias, a bias random walk and white noise.

#include <Eigen/Core>
#include <cstdint>
#include <vector>
#include "adit/imu_sample.hpp"

#include "adit/sim/trajectory.hpp"

namespace adit::sim {

struct ImuConfig {
  double gravity_mps2 = 9.80665;
  double gyro_noise_density = 3.0e-4;   ///< rad/s/sqrt(Hz)
  double accel_noise_density = 2.0e-3;  ///< m/s^2/sqrt(Hz)
  double gyro_bias_sigma = 3.0e-3;      ///< turn-on bias, rad/s, 1 sigma per axis
  double accel_bias_sigma = 3.0e-2;     ///< turn-on bias, m/s^2
  double gyro_bias_walk = 2.0e-5;       ///< rad/s^2/sqrt(Hz)
  double accel_bias_walk = 3.0e-4;      ///< m/s^3/sqrt(Hz)
};

struct ImuStream {
  std::vector<ImuSample> samples;  ///< one per trajectory sample (ends excluded)
  Eigen::Vector3d gyro_bias0 = Eigen::Vector3d::Zero();  ///< turn-on biases
  Eigen::Vector3d accel_bias0 = Eigen::Vector3d::Zero();
};

/// Noise-free when `noisy` is false (for checks against the trajectory).
ImuStream simulate_imu(const SimTrajectory& trajectory, const ImuConfig& config, bool noisy,
                       std::uint64_t seed);

}  // namespace adit::sim
