#include "adit/slam/frame_registration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "adit/registration/parallel.hpp"
#include "adit/registration/point_to_plane.hpp"
#include "adit/registration/skew.hpp"

namespace adit::slam {
namespace {

using registration::Matrix6d;
using registration::skew;
using registration::Vector6d;

using Accum = registration::PlaneSums;

void evaluate_range(const std::vector<Eigen::Vector3d>& src, std::size_t begin, std::size_t end,
                    const LocalMap& map, const Eigen::Isometry3d& T, double max_d, double kernel,
                    Accum& a) {
  const Eigen::Matrix3d R = T.linear();
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector3d rp = R * src[i];
    const Eigen::Vector3d p = rp + T.translation();
    const MapMatch m = map.nearest(p, max_d);
    if (!m.found || m.normal.isZero()) continue;
    const double r = m.normal.dot(p - m.point);
    a.add(rp, m.normal, r,
          registration::kernel_weight(registration::RobustKernel::geman_mcclure, kernel, r));
  }
}

// Two halves (on TBB's shared workers with threads > 1), summed in a fixed order: the result
// does not depend on the thread count.
Accum evaluate(const std::vector<Eigen::Vector3d>& src, const LocalMap& map,
               const Eigen::Isometry3d& T, double max_d, double kernel, int threads) {
  std::array<Accum, 2> halves;
  const std::size_t half = src.size() / 2;
  registration::detail::parallel_chunks(2, src.size() > 256 ? threads : 1, [&](int h) {
    evaluate_range(src, h == 0 ? 0 : half, h == 0 ? half : src.size(), map, T, max_d, kernel,
                   halves[static_cast<std::size_t>(h)]);
  });
  halves[0] += halves[1];
  return halves[0];
}

// y = (M S)^-1 delta: normalised coordinates of a raw pose change (see information.hpp).
Matrix6d to_normalised(const registration::Information& info) {
  Matrix6d Minv = Matrix6d::Identity();
  Minv.topRightCorner<3, 3>() = -skew(info.centroid);
  Matrix6d Sinv = Matrix6d::Identity();
  Sinv.bottomRightCorner<3, 3>() = info.lever;
  return Sinv * Minv;
}

Vector6d pose_delta(const Eigen::Isometry3d& T, const Eigen::Isometry3d& T0) {
  Vector6d d;
  d.head<3>() = T.translation() - T0.translation();
  const Eigen::AngleAxisd aa(T.linear() * T0.linear().transpose());
  d.tail<3>() = aa.axis() * aa.angle();
  return d;
}

}  // namespace

Eigen::Matrix<double, Eigen::Dynamic, 6> weak_rows(const registration::Information& info,
                                                   const std::vector<int>& directions) {
  Eigen::Matrix<double, Eigen::Dynamic, 6> P(static_cast<int>(directions.size()), 6);
  const Matrix6d A = to_normalised(info);
  for (std::size_t i = 0; i < directions.size(); ++i)
    P.row(static_cast<int>(i)) = info.eigenvectors.col(directions[i]).transpose() * A;
  return P;
}

Eigen::Matrix3d translation_covariance(const registration::Information& info, double sigma,
                                       const std::vector<int>& weak, double weak_variance) {
  // In normalised coordinates: cov_y = sigma^2 / n U diag(1/lambda) U^T; weak ones replaced.
  const double n = std::max<double>(1.0, static_cast<double>(info.residuals));
  registration::Vector6d inv;
  for (int i = 0; i < 6; ++i) inv(i) = sigma * sigma / (n * std::max(info.eigenvalues(i), 1e-9));
  for (int i : weak) inv(i) = 0;
  const Matrix6d cov_y = info.eigenvectors * inv.asDiagonal() * info.eigenvectors.transpose();
  const Matrix6d B = to_normalised(info).inverse();
  Eigen::Matrix3d cov = (B * cov_y * B.transpose()).topLeftCorner<3, 3>();
  // The weak directions' translation part gets weak_variance.
  for (const Eigen::Vector3d& u : weak_translations(info, weak))
    cov += weak_variance * u * u.transpose();
  return 0.5 * (cov + cov.transpose());
}

std::vector<Eigen::Vector3d> weak_translations(const registration::Information& info,
                                               const std::vector<int>& weak) {
  const Matrix6d B = to_normalised(info).inverse();
  std::vector<Eigen::Vector3d> out;
  for (int i : weak) {
    const Eigen::Vector3d u = (B * info.eigenvectors.col(i)).head<3>();
    if (u.norm() > 1e-6) out.push_back(u.normalized());
  }
  return out;
}

FrameRegistration register_frame(const std::vector<Eigen::Vector3d>& source, const LocalMap& map,
                                 const Eigen::Isometry3d& T_pred, double max_distance,
                                 const FrameRegistrationConfig& config) {
  if (!(max_distance > 0) || config.max_iterations < 0 || !(config.kernel_ratio > 0) ||
      !(config.prior_weight >= 0))
    throw std::invalid_argument(
        "register_frame: max_distance and kernel_ratio must be positive, max_iterations and "
        "prior_weight non-negative");
  FrameRegistration out;
  Eigen::Isometry3d T = T_pred;
  const double kernel = config.kernel_ratio * max_distance;
  Accum cur = evaluate(source, map, T, max_distance, kernel, config.num_threads);
  out.information_at_prediction = cur.information(config.information);
  Eigen::Matrix<double, Eigen::Dynamic, 6> P(0, 6);
  if (config.hold_weak_directions && cur.n >= 6) {
    out.held = out.information_at_prediction.weak_directions;
    P = weak_rows(out.information_at_prediction, out.held);
  }
  const Matrix6d prior = config.prior_weight * static_cast<double>(cur.n) * P.transpose() * P;
  for (int it = 0; it < config.max_iterations && cur.n >= 6; ++it) {
    Matrix6d H = cur.H + prior;
    const Vector6d g = cur.g + prior * pose_delta(T, T_pred);
    H.diagonal().array() += 1e-9 * std::max(H.trace(), 1e-12);
    const Vector6d d = -H.ldlt().solve(g);
    if (!d.allFinite()) break;
    const double a = d.tail<3>().norm();
    Eigen::Isometry3d next = Eigen::Isometry3d::Identity();
    next.linear() = (a > 0 ? Eigen::AngleAxisd(a, d.tail<3>() / a).toRotationMatrix()
                           : Eigen::Matrix3d::Identity()) *
                    T.linear();
    next.translation() = T.translation() + d.head<3>();
    T = next;
    ++out.iterations;
    cur = evaluate(source, map, T, max_distance, kernel, config.num_threads);
    if (d.head<3>().norm() + 10.0 * a < config.convergence_m) {
      out.converged = true;
      break;
    }
  }
  out.T_odom_sensor = T;
  out.inliers = cur.n;
  out.rmse = cur.n > 0 ? std::sqrt(cur.sum_r2 / static_cast<double>(cur.n)) : 0.0;
  out.information = cur.information(config.information);
  return out;
}

}  // namespace adit::slam
