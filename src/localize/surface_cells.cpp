#include "adit/localize/surface_cells.hpp"

#include <algorithm>

#include "adit/localize/free_space.hpp"

namespace adit::localize {

SurfaceCells::SurfaceCells(const registration::Points& points, const registration::Normals& normals,
                           double voxel)
    : voxel_(voxel) {
  std::unordered_map<std::uint64_t, int> counts;
  for (std::size_t i = 0; i < points.size() && i < normals.size(); ++i) {
    if (!normals[i].allFinite() || !points[i].allFinite()) continue;
    const std::uint64_t key = voxel_key(points[i].cast<double>(), voxel);
    Plane& c = cells_[key];
    c.centroid += points[i];
    c.normal += normals[i];
    ++counts[key];
  }
  for (auto& [key, c] : cells_) {
    c.centroid /= static_cast<float>(counts[key]);
    if (c.normal.norm() > 0) c.normal.normalize();
  }
}

const SurfaceCells::Plane* SurfaceCells::facing(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                                                double min_cos) const {
  const auto it = cells_.find(voxel_key(p, voxel_));
  if (it == cells_.end() || it->second.normal.cast<double>().dot(n) < min_cos) return nullptr;
  return &it->second;
}

bool SurfaceCells::agrees(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                          double min_cos) const {
  return facing(p, n, min_cos) != nullptr;
}

double SurfaceCells::support(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                             double min_cos) const {
  const Plane* c = facing(p, n, min_cos);
  if (!c) return 0;
  const double d = c->normal.cast<double>().dot(p - c->centroid.cast<double>()) / voxel_;
  return std::max(0.0, 1 - d * d);
}

}  // namespace adit::localize
