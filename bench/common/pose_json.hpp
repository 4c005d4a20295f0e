#pragma once
// Poses in the benchmarks' JSON (scenario manifests, results): 4x4 matrices as 16 numbers,
// row-major.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace adit::bench {

inline Eigen::Isometry3d matrix_pose(const nlohmann::json& m) {
  if (!m.is_array() || m.size() != 16) throw std::runtime_error("a pose must be 16 numbers");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m[static_cast<std::size_t>(4 * r + c)].get<double>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = M.topLeftCorner<3, 3>();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

inline nlohmann::json pose_json(const Eigen::Isometry3d& T) {
  nlohmann::json a = nlohmann::json::array();
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(M(r, c));
  return a;
}

}  // namespace adit::bench
