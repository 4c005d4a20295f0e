#include "adit/localize/free_space.hpp"

#include <algorithm>
#include <cmath>

namespace adit::localize {
namespace {

constexpr std::int64_t kBias = 1 << 20;  // voxel coordinates within +-2^20 cells

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x + kBias) << 42) |
         (static_cast<std::uint64_t>(y + kBias) << 21) | static_cast<std::uint64_t>(z + kBias);
}

int nearest_origin(const RayOrigins& o, const Eigen::Vector3f& p) {
  int best = 0;
  float best_d = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < o.positions.size(); ++i) {
    const float d = (o.positions[i] - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

OccupancyGrid::OccupancyGrid(const registration::Points& map_points, double voxel) : voxel_(voxel) {
  keys_.reserve(map_points.size());
  for (const auto& p : map_points) keys_.insert(voxel_key(p.cast<double>(), voxel_));
}

std::uint64_t voxel_key(const Eigen::Vector3d& p, double voxel) {
  const auto c = [voxel](double v) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(v / voxel)), -kBias + 1,
                                    kBias - 1);
  };
  return pack(c(p.x()), c(p.y()), c(p.z()));
}

bool OccupancyGrid::occupied(const Eigen::Vector3d& p) const {
  return keys_.contains(voxel_key(p, voxel_));
}

double free_space_violation(const registration::Points& scan, const registration::Normals& normals,
                            const RayOrigins& origins, const Eigen::Isometry3d& T_map_scan,
                            const OccupancyGrid& grid, const FreeSpaceConfig& config) {
  if (origins.positions.empty() || scan.empty() || grid.size() == 0) return 0.0;
  const std::size_t stride = std::max<std::size_t>(
      1, scan.size() / static_cast<std::size_t>(std::max(1, config.max_rays)));
  const double step = grid.voxel() * 0.5;
  int tested = 0, violated = 0;
  for (std::size_t i = 0; i < scan.size(); i += stride) {
    const int oi =
        origins.point_origin.empty() ? nearest_origin(origins, scan[i]) : origins.point_origin[i];
    const Eigen::Vector3f ray = scan[i] - origins.positions[static_cast<std::size_t>(oi)];
    const float ray_len = ray.norm();
    if (ray_len <= config.skip_start + config.skip_end) continue;
    if (normals.size() == scan.size()) {
      if (!normals[i].allFinite() ||
          std::abs(normals[i].dot(ray)) < config.min_incidence_cos * ray_len)
        continue;
    }
    const Eigen::Vector3d from =
        T_map_scan * origins.positions[static_cast<std::size_t>(oi)].cast<double>();
    const Eigen::Vector3d dir = T_map_scan.linear() * ray.cast<double>() / ray_len;
    const double len = ray_len;
    ++tested;
    for (double s = config.skip_start; s < len - config.skip_end; s += step) {
      if (grid.occupied(from + s * dir)) {
        ++violated;
        break;
      }
    }
  }
  return tested ? static_cast<double>(violated) / tested : 0.0;
}

}  // namespace adit::localize
