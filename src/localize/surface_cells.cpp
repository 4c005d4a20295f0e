#include "adit/localize/surface_cells.hpp"

#include <algorithm>
#include <unordered_map>

#include "adit/localize/free_space.hpp"

namespace adit::localize {
namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // voxel_key packs 63 bits: never a key

std::uint64_t slot_of(std::uint64_t key) {  // MurmurHash3's 64-bit finalizer
  key ^= key >> 33;
  key *= 0xff51afd7ed558ccdULL;
  key ^= key >> 33;
  key *= 0xc4ceb9fe1a85ec53ULL;
  return key ^ (key >> 33);
}

}  // namespace

SurfaceCells::SurfaceCells(const registration::Points& points, const registration::Normals& normals,
                           double voxel)
    : voxel_(voxel) {
  std::unordered_map<std::uint64_t, std::pair<Plane, int>> sums;
  for (std::size_t i = 0; i < points.size() && i < normals.size(); ++i) {
    if (!normals[i].allFinite() || !points[i].allFinite()) continue;
    auto& [c, count] = sums[voxel_key(points[i].cast<double>(), voxel)];
    c.centroid += points[i];
    c.normal += normals[i];
    ++count;
  }
  std::size_t capacity = 2;
  while (capacity < 2 * sums.size()) capacity *= 2;
  keys_.assign(capacity, kEmpty);
  planes_.assign(capacity, Plane{});
  mask_ = capacity - 1;
  for (auto& [key, sum] : sums) {
    auto& [c, count] = sum;
    c.centroid /= static_cast<float>(count);
    if (c.normal.norm() > 0) c.normal.normalize();
    std::uint64_t slot = slot_of(key) & mask_;
    while (keys_[slot] != kEmpty) slot = (slot + 1) & mask_;
    keys_[slot] = key;
    planes_[slot] = c;
  }
}

const SurfaceCells::Plane* SurfaceCells::find(std::uint64_t key) const {
  if (keys_.empty()) return nullptr;
  for (std::uint64_t slot = slot_of(key) & mask_;; slot = (slot + 1) & mask_) {
    if (keys_[slot] == key) return &planes_[slot];
    if (keys_[slot] == kEmpty) return nullptr;
  }
}

const SurfaceCells::Plane* SurfaceCells::facing(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                                                double min_cos) const {
  const Plane* c = find(voxel_key(p, voxel_));
  if (!c || c->normal.cast<double>().dot(n) < min_cos) return nullptr;
  return c;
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
