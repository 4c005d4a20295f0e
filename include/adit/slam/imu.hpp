#pragma once
// IMU samples and their integration between two times (gyro for rotation, accelerometer
// rotated into the odometry frame for the velocity and position increments).

#include <Eigen/Geometry>
#include <vector>
#include "adit/imu_sample.hpp"

namespace adit::slam {

/// Increments over [t0, t1], starting at orientation R0 (odometry frame <- body), with
/// the gyro bias removed; gravity and the accelerometer bias are NOT removed here
/// (the motion filter estimates them as one world-frame correction).
struct ImuIncrement {
  Eigen::Matrix3d R1 = Eigen::Matrix3d::Identity();  ///< orientation at t1
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();      ///< sum of R f dt, m/s (odometry frame)
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();      ///< double integral of R f, m
  int samples = 0;                                   ///< samples that fell in [t0, t1]
};

/// Samples must be sorted by time. Piecewise-constant integration (each sample holds until
/// the next one); outside the samples' span the nearest sample is held.
ImuIncrement integrate_imu(const std::vector<ImuSample>& samples, double t0, double t1,
                           const Eigen::Matrix3d& R0, const Eigen::Vector3d& gyro_bias);

/// The gyro-integrated orientation over a span, relative to the orientation at its start:
/// R[k] at t[k] (every sample boundary in the span, and both ends). Within an interval the
/// rate is constant, so at() interpolates exactly by slerp.
struct RotationTrack {
  std::vector<double> t;              ///< s, increasing
  std::vector<Eigen::Quaterniond> R;  ///< start frame <- body at t[k]
  /// Orientation at `time`, held at the ends outside the span.
  Eigen::Quaterniond at(double time) const;
};

/// Same sample conventions as integrate_imu; an empty track when there are no samples or
/// t1 <= t0.
RotationTrack integrate_rotation(const std::vector<ImuSample>& samples, double t0, double t1,
                                 const Eigen::Vector3d& gyro_bias);

}  // namespace adit::slam
