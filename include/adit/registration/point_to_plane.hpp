#pragma once
// One Gauss-Newton step's sums over point-to-plane residuals and the robust kernels that
// weigh them: what the Localizer's ICP and SLAM's frame registration both accumulate.

#include <Eigen/Geometry>
#include <cstddef>

#include "adit/registration/information.hpp"

namespace adit::registration {

enum class RobustKernel { none, huber, cauchy, tukey, geman_mcclure };

/// IRLS weight of residual r (m) under `kernel` of width k (m).
double kernel_weight(RobustKernel kernel, double k, double r);

/// Residuals r = n . (R p + t - q) with J = [n, (R p) x n], the left perturbation of
/// information.hpp, and the moments of R p that the information's normalisation needs.
struct PlaneSums {
  Matrix6d H = Matrix6d::Zero();                       ///< sum of w J J^T: the step's normal matrix
  Vector6d g = Vector6d::Zero();                       ///< sum of w r J
  Matrix6d info = Matrix6d::Zero();                    ///< sum of J J^T, unweighted
  Eigen::Vector3d sum_rp = Eigen::Vector3d::Zero();    ///< sum of R p
  Eigen::Matrix3d sum_rprp = Eigen::Matrix3d::Zero();  ///< sum of (R p)(R p)^T
  double sum_r2 = 0;                                   ///< sum of r^2, unweighted
  std::size_t n = 0;                                   ///< correspondences

  /// A correspondence of rotated source point `rp` whose target plane has unit `normal`,
  /// residual r and IRLS weight w.
  void add(const Eigen::Vector3d& rp, const Eigen::Vector3d& normal, double r, double w) {
    Vector6d J;
    J << normal, rp.cross(normal);
    H.noalias() += w * J * J.transpose();
    g.noalias() += w * r * J;
    info.noalias() += J * J.transpose();
    sum_r2 += r * r;
    add_point(rp);
  }
  /// A correspondence's moments alone (a caller with residuals of its own kind).
  void add_point(const Eigen::Vector3d& rp) {
    sum_rp += rp;
    sum_rprp.noalias() += rp * rp.transpose();
    ++n;
  }
  PlaneSums& operator+=(const PlaneSums& o);
  /// The information of these residuals (information.hpp) about the source origin.
  Information information(const InformationConfig& config) const;
};

}  // namespace adit::registration
