#include "adit/slam/local_map.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace adit::slam {

LocalMap::LocalMap(const LocalMapConfig& config) : config_(config) {
  if (!(config.voxel_size > 0.01) || config.max_points_per_voxel < 1 ||
      !(config.max_distance > 0) || config.min_normal_points < 3)
    throw std::invalid_argument(
        "LocalMap: voxel_size must be > 0.01 m, max_points_per_voxel >= 1, max_distance > 0, "
        "min_normal_points >= 3");
}

LocalMap::Key LocalMap::key(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p / config_.voxel_size).array().floor();
  return {static_cast<std::int32_t>(q.x()), static_cast<std::int32_t>(q.y()),
          static_cast<std::int32_t>(q.z())};
}

void LocalMap::refresh_normal(const Key& k) {
  Voxel& v = voxels_.at(k);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
  int n = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = voxels_.find({k.x + dx, k.y + dy, k.z + dz});
        if (it == voxels_.end()) continue;
        for (const auto& p : it->second.points) {
          sum += p;
          sq.noalias() += p * p.transpose();
          ++n;
        }
      }
  v.normal.setZero();
  if (n < config_.min_normal_points) return;
  const Eigen::Vector3d c = sum / n;
  const Eigen::Matrix3d C = sq / n - c * c.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);
  const Eigen::Vector3d ev = es.eigenvalues();
  // Planar only: the smallest spread well below the middle one.
  if (!(ev(0) < 0.25 * ev(1))) return;
  v.normal = es.eigenvectors().col(0).normalized();
}

void LocalMap::add(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& sensor) {
  std::vector<Key> touched;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const Key k = key(p);
    Voxel& v = voxels_[k];
    if (static_cast<int>(v.points.size()) >= config_.max_points_per_voxel) continue;
    if (v.points.empty()) v.points.reserve(static_cast<std::size_t>(config_.max_points_per_voxel));
    v.points.push_back(p);
    touched.push_back(k);
  }
  const double r2 = config_.max_distance * config_.max_distance;
  for (auto it = voxels_.begin(); it != voxels_.end();) {
    if (it->second.points.empty() || (it->second.points.front() - sensor).squaredNorm() > r2)
      it = voxels_.erase(it);
    else
      ++it;
  }
  std::sort(touched.begin(), touched.end(), [](const Key& a, const Key& b) {
    return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
  });
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (const Key& k : touched)
    if (voxels_.count(k)) refresh_normal(k);
}

MapMatch LocalMap::nearest(const Eigen::Vector3d& p, double max_distance) const {
  MapMatch best;
  best.squared_distance = max_distance * max_distance;
  const Key k = key(p);
  const Voxel* bv = nullptr;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = voxels_.find({k.x + dx, k.y + dy, k.z + dz});
        if (it == voxels_.end()) continue;
        for (const auto& q : it->second.points) {
          const double d2 = (q - p).squaredNorm();
          if (d2 < best.squared_distance) {
            best.squared_distance = d2;
            best.point = q;
            bv = &it->second;
          }
        }
      }
  if (bv) {
    best.found = true;
    best.normal = bv->normal;
  }
  return best;
}

std::size_t LocalMap::num_points() const {
  std::size_t n = 0;
  for (const auto& [k, v] : voxels_) n += v.points.size();
  return n;
}

std::vector<Eigen::Vector3d> LocalMap::points() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(num_points());
  for (const auto& [k, v] : voxels_) out.insert(out.end(), v.points.begin(), v.points.end());
  return out;
}

}  // namespace adit::slam
