#include "adit/registration/information.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "adit/registration/skew.hpp"

namespace adit::registration {

std::string_view pose_axis_name(PoseAxis axis) {
  switch (axis) {
    case PoseAxis::x:
      return "x";
    case PoseAxis::y:
      return "y";
    case PoseAxis::z:
      return "z";
    case PoseAxis::roll:
      return "roll";
    case PoseAxis::pitch:
      return "pitch";
    case PoseAxis::yaw:
      return "yaw";
  }
  return "?";
}

Information make_information(const Matrix6d& H, std::size_t residuals,
                             const Eigen::Vector3d& centroid, const Eigen::Matrix3d& spread,
                             const InformationConfig& config) {
  if (!H.allFinite() || !centroid.allFinite() || !spread.allFinite())
    throw std::invalid_argument("make_information: input is not finite");
  Information info;
  info.matrix = 0.5 * (H + H.transpose());
  info.residuals = residuals;
  info.centroid = centroid;
  if (residuals == 0) return info;
  // Rotations about the centroid instead of the source origin.
  Matrix6d M = Matrix6d::Identity();
  M.topRightCorner<3, 3>() = skew(centroid);
  const Matrix6d Hc = M.transpose() * info.matrix * M;
  // Lever arms: G = tr(C) I - C (inertia per point), S_rot = G^-1/2.
  const Eigen::Matrix3d C = 0.5 * (spread + spread.transpose());
  const Eigen::Matrix3d G = C.trace() * Eigen::Matrix3d::Identity() - C;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> gs(G);
  const double gfloor = std::max(1e-12 * gs.eigenvalues().maxCoeff(), 1e-300);
  const Eigen::Vector3d gev = gs.eigenvalues().cwiseMax(gfloor);
  info.lever = gs.eigenvectors() * gev.cwiseSqrt().asDiagonal() * gs.eigenvectors().transpose();
  Matrix6d S = Matrix6d::Identity();
  S.bottomRightCorner<3, 3>() = gs.eigenvectors() * gev.cwiseSqrt().cwiseInverse().asDiagonal() *
                                gs.eigenvectors().transpose();
  info.normalized = S.transpose() * Hc * S / static_cast<double>(residuals);
  info.normalized = 0.5 * (info.normalized + info.normalized.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(info.normalized);
  info.eigenvalues = es.eigenvalues();
  info.eigenvectors = es.eigenvectors();
  for (int i = 0; i < 6; ++i)
    if (info.eigenvalues(i) < config.weak_eigenvalue) info.weak_directions.push_back(i);
  return info;
}

double Information::weakest_margin() const {
  if (eigenvalues(0) <= 0.0) return std::numeric_limits<double>::infinity();
  return eigenvalues(1) / eigenvalues(0);
}

PoseAxis Information::dominant_axis(int i) const {
  // Rotation part back to radians, then to metres at each axis's own lever arm.
  const Vector6d v = eigenvectors.col(i);
  const Eigen::Vector3d w = lever.inverse() * v.tail<3>();
  Vector6d m;
  m.head<3>() = v.head<3>();
  for (int k = 0; k < 3; ++k) m(3 + k) = w(k) * lever(k, k);
  int best = 0;
  m.cwiseAbs().maxCoeff(&best);
  return static_cast<PoseAxis>(best);
}

Matrix6d Information::covariance(double sigma) const {
  // Unconstrained directions get a huge but finite variance (eigenvalue floored at 1e-12
  // of the largest) so the matrix stays usable and still says "unknown" there.
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(matrix);
  const Vector6d ev = es.eigenvalues();
  const double floor = std::max(1e-12 * ev.maxCoeff(), std::numeric_limits<double>::min());
  Vector6d inv;
  for (int i = 0; i < 6; ++i) inv(i) = 1.0 / std::max(ev(i), floor);
  return sigma * sigma * es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace adit::registration
