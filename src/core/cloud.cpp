#include "adit/cloud.hpp"

#include <stdexcept>

namespace adit {

Bounds bounds(const PointCloud& cloud) {
  Bounds b;
  if (cloud.empty()) return b;
  Eigen::Vector3f lo = cloud.points.front(), hi = cloud.points.front();
  for (const auto& p : cloud.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  b.min = cloud.origin + lo.cast<double>();
  b.max = cloud.origin + hi.cast<double>();
  return b;
}

void check_consistent(const PointCloud& cloud) {
  const auto n = cloud.size();
  auto check = [n](std::size_t m, const char* what) {
    if (m != 0 && m != n)
      throw std::invalid_argument(std::string("cloud attribute '") + what + "' has " +
                                  std::to_string(m) + " values for " + std::to_string(n) +
                                  " points");
  };
  check(cloud.intensity.size(), "intensity");
  check(cloud.time.size(), "time");
  check(cloud.ring.size(), "ring");
  check(cloud.classification.size(), "classification");
}

void set_origin(PointCloud& cloud, const Eigen::Vector3d& new_origin) {
  const Eigen::Vector3d shift = cloud.origin - new_origin;
  for (auto& p : cloud.points) p = (p.cast<double>() + shift).cast<float>();
  cloud.origin = new_origin;
}

}  // namespace adit
