#pragma once
// The cross-product matrix, skew(v) x = v.cross(x): the rotation part of every SE(3)
// Jacobian here (ICP, its information matrix, SLAM's frame registration and deskewing).

#include <Eigen/Core>

namespace adit::registration {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace adit::registration
