#include "adit/slam/motion_filter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>

namespace adit::slam {
namespace {

// `dirs` orthonormalised in order; near-duplicates are dropped.
std::vector<Eigen::Vector3d> orthonormal(const std::vector<Eigen::Vector3d>& dirs) {
  std::vector<Eigen::Vector3d> basis;
  for (Eigen::Vector3d u : dirs) {
    for (const auto& b : basis) u -= u.dot(b) * b;
    if (u.norm() < 1e-6) continue;
    basis.push_back(u.normalized());
  }
  return basis;
}

}  // namespace

MotionFilter::MotionFilter(const MotionFilterConfig& config, bool with_imu,
                           const Eigen::Vector3d& p0, const Eigen::Vector3d& c0)
    : config_(config), imu_(with_imu) {
  x_.head<3>() = p0;
  if (imu_) x_.tail<3>() = c0;
  P_.diagonal().segment<3>(3).setConstant(0.01);  // starts at rest, give or take 0.1 m/s
  if (imu_)
    P_.diagonal().tail<3>().setConstant(config.initial_correction_sigma *
                                        config.initial_correction_sigma);
}

void MotionFilter::predict(double T, const Eigen::Vector3d& dp, const Eigen::Vector3d& dv) {
  Matrix9d F = Matrix9d::Identity();
  F.block<3, 3>(0, 3) = T * Eigen::Matrix3d::Identity();
  if (imu_) {
    F.block<3, 3>(0, 6) = 0.5 * T * T * Eigen::Matrix3d::Identity();
    F.block<3, 3>(3, 6) = T * Eigen::Matrix3d::Identity();
  }
  x_ = F * x_;
  if (imu_) {
    x_.head<3>() += dp;
    x_.segment<3>(3) += dv;
  }
  const double q = imu_ ? config_.imu_velocity_noise : config_.velocity_noise;
  Matrix9d Q = Matrix9d::Zero();
  // Random acceleration: white noise of density q on v (and its integral on p).
  Q.block<3, 3>(0, 0) = (q * q * T * T * T / 3) * Eigen::Matrix3d::Identity();
  Q.block<3, 3>(0, 3) = Q.block<3, 3>(3, 0) = (q * q * T * T / 2) * Eigen::Matrix3d::Identity();
  Q.block<3, 3>(3, 3) = (q * q * T) * Eigen::Matrix3d::Identity();
  if (imu_)
    Q.block<3, 3>(6, 6) =
        (config_.correction_noise * config_.correction_noise * T) * Eigen::Matrix3d::Identity();
  P_ = F * P_ * F.transpose() + Q;
}

void MotionFilter::update(const Eigen::Vector3d& position, const Eigen::Matrix3d& covariance,
                          const std::vector<Eigen::Vector3d>& held) {
  Eigen::Matrix<double, 3, 9> H = Eigen::Matrix<double, 3, 9>::Zero();
  H.leftCols<3>().setIdentity();
  const Eigen::Matrix3d S = H * P_ * H.transpose() + covariance;
  Eigen::Matrix<double, 9, 3> K = P_ * H.transpose() * S.inverse();
  if (!held.empty()) {
    // Projector off the held directions, applied to p, v and c alike.
    Eigen::Matrix3d Pi = Eigen::Matrix3d::Identity();
    for (const auto& b : orthonormal(held)) Pi -= b * b.transpose();
    for (int b = 0; b < 3; ++b) K.middleRows<3>(3 * b) = Pi * K.middleRows<3>(3 * b);
  }
  x_ += K * (position - x_.head<3>());
  const Matrix9d I_KH = Matrix9d::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * covariance * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

void MotionFilter::hold_velocity(const std::vector<Eigen::Vector3d>& held,
                                 const Eigen::Vector3d& v_ref, double sigma) {
  if (!(sigma > 0)) throw std::invalid_argument("MotionFilter::hold_velocity: sigma must be > 0");
  for (const Eigen::Vector3d& n : orthonormal(held)) {
    Eigen::Matrix<double, 1, 9> H = Eigen::Matrix<double, 1, 9>::Zero();
    H.segment<3>(3) = n.transpose();
    const double S = (H * P_ * H.transpose())(0, 0) + sigma * sigma;
    const Vector9d K = P_ * H.transpose() / S;
    x_ += K * (n.dot(v_ref) - n.dot(x_.segment<3>(3)));
    const Matrix9d I_KH = Matrix9d::Identity() - K * H;
    P_ = I_KH * P_ * I_KH.transpose() + (sigma * sigma) * K * K.transpose();
    P_ = 0.5 * (P_ + P_.transpose()).eval();
  }
}

}  // namespace adit::slam
