#include "adit/registration/point_to_plane.hpp"

#include <cmath>

namespace adit::registration {

double kernel_weight(RobustKernel kernel, double k, double r) {
  const double a = std::abs(r);
  switch (kernel) {
    case RobustKernel::none:
      return 1.0;
    case RobustKernel::huber:
      return a <= k ? 1.0 : k / a;
    case RobustKernel::cauchy:
      return 1.0 / (1.0 + (r / k) * (r / k));
    case RobustKernel::tukey: {
      if (a >= k) return 0.0;
      const double u = 1.0 - (r / k) * (r / k);
      return u * u;
    }
    case RobustKernel::geman_mcclure: {
      const double k2 = k * k;
      const double den = k2 + r * r;
      return k2 * k2 / (den * den);
    }
  }
  return 1.0;
}

PlaneSums& PlaneSums::operator+=(const PlaneSums& o) {
  H += o.H;
  g += o.g;
  info += o.info;
  sum_rp += o.sum_rp;
  sum_rprp += o.sum_rprp;
  sum_r2 += o.sum_r2;
  n += o.n;
  return *this;
}

Information PlaneSums::information(const InformationConfig& config) const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  if (n > 0) {
    c = sum_rp / static_cast<double>(n);
    spread = sum_rprp / static_cast<double>(n) - c * c.transpose();
  }
  return make_information(info, n, c, spread, config);
}

}  // namespace adit::registration
