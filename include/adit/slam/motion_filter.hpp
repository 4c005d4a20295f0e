#pragma once
// Translation motion model of the odometry: a linear Kalman filter on position p, velocity v
// (odometry frame) and, with an IMU, a constant world-frame acceleration correction c
// (gravity plus the accelerometer bias seen in the odometry frame):
//   p' = p + v T + (dp_imu + c T^2 / 2),   v' = v + (dv_imu + c T),   c' = c.
// Without an IMU the model is constant velocity (c and the IMU terms are zero). Each frame's
// registration measures p with a covariance from its information matrix, huge along the
// directions it held, and the update's gain is projected off those directions (a fix that
// is precise across a weak direction a few tenths of a degree off the filter's own would
// otherwise slide p along it). So in a degenerate stretch the filter carries on with its
// own velocity (constant velocity, or the integrated IMU) instead of sliding with the scan
// matcher; with an IMU, hold_velocity() keeps the slow part of that integral honest.

#include <Eigen/Core>
#include <vector>

namespace adit::slam {

struct MotionFilterConfig {
  double velocity_noise = 0.5;       ///< m/s^2 per sqrt(Hz), random acceleration (no IMU)
  double imu_velocity_noise = 0.05;  ///< m/s^2 per sqrt(Hz) (with IMU: its noise and tilt errors)
  double correction_noise = 2e-3;    ///< m/s^3 per sqrt(Hz), drift of c
  double initial_correction_sigma = 1.5;  ///< m/s^2, c's prior (unknown tilt and bias)
};

class MotionFilter {
 public:
  using Vector9d = Eigen::Matrix<double, 9, 1>;
  using Matrix9d = Eigen::Matrix<double, 9, 9>;

  MotionFilter(const MotionFilterConfig& config, bool with_imu, const Eigen::Vector3d& p0,
               const Eigen::Vector3d& c0);

  /// Predicts over T seconds; dp, dv: the IMU's increments (zero without IMU).
  void predict(double T, const Eigen::Vector3d& dp, const Eigen::Vector3d& dv);
  /// Updates with a measured position and its covariance (m^2). Along `held` (unit
  /// directions the measurement does not constrain) the state keeps its prediction: the gain
  /// is projected off them, so a precise measurement across a slightly tilted weak direction
  /// cannot slide the position along it.
  void update(const Eigen::Vector3d& position, const Eigen::Matrix3d& covariance,
              const std::vector<Eigen::Vector3d>& held = {});

  /// A weak pseudo-measurement: the velocity along each of `held` (unit directions, as in
  /// update()) is `v_ref`'s, to `sigma` (m/s). Along a direction no registration sees, the
  /// IMU's double integral is all there is, and a drift in the attitude turns gravity into a
  /// slow false acceleration; repeated every frame, this leaves the IMU the quick changes of
  /// speed and, through c, takes the slow ones for that leak. Throws std::invalid_argument
  /// unless sigma > 0.
  void hold_velocity(const std::vector<Eigen::Vector3d>& held, const Eigen::Vector3d& v_ref,
                     double sigma);

  Eigen::Vector3d position() const { return x_.head<3>(); }
  Eigen::Vector3d velocity() const { return x_.segment<3>(3); }
  Eigen::Vector3d correction() const { return x_.tail<3>(); }
  void set_velocity(const Eigen::Vector3d& v) { x_.segment<3>(3) = v; }

 private:
  MotionFilterConfig config_;
  bool imu_;
  Vector9d x_ = Vector9d::Zero();
  Matrix9d P_ = Matrix9d::Zero();
};

}  // namespace adit::slam
