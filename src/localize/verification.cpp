#include "adit/localize/verification.hpp"

#include "adit/registration/surface_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace adit::localize {

Verification verify_hypothesis(const registration::Points& scan,
                               const registration::Normals& scan_normals, const RayOrigins& origins,
                               const Eigen::Isometry3d& T_map_scan,
                               const registration::PointIndex& map,
                               const registration::Normals& map_normals,
                               const OccupancyGrid& occupancy, const VerificationConfig& config) {
  Verification v;
  if (scan.empty()) return v;
  const Eigen::Isometry3f T = T_map_scan.cast<float>();
  const float cos_max = static_cast<float>(std::cos(config.normal_angle_deg * M_PI / 180.0));
  const bool have_scan_normals = scan_normals.size() == scan.size();
  // Coverage: cells of the scan (in its own frame, keyed as free_space.hpp keys voxels) with
  // at least one supported point.
  std::unordered_map<std::uint64_t, bool> cells;
  std::vector<float> agreeing;  // distances within 3 bands of points whose normals agree
  agreeing.reserve(scan.size());
  double sum_sq = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    auto& cell_supported = cells[voxel_key(scan[i].cast<double>(), config.coverage_cell)];
    const Eigen::Vector3f q = T * scan[i];
    const auto nb = map.nearest(q, static_cast<float>(config.search_radius));
    if (!nb.found()) continue;
    const Eigen::Vector3f& n_map = map_normals[static_cast<std::size_t>(nb.index)];
    if (!n_map.allFinite()) continue;
    const float dist = std::abs(n_map.dot(q - map.points()[static_cast<std::size_t>(nb.index)]));
    if (have_scan_normals && scan_normals[i].allFinite()) {
      const Eigen::Vector3f n_scan = T.linear() * scan_normals[i];
      if (n_scan.dot(n_map) < cos_max) continue;
    }
    if (dist <= 3 * config.distance) agreeing.push_back(dist);
    if (dist > config.distance) continue;
    ++v.supported;
    sum_sq += static_cast<double>(dist) * dist;
    cell_supported = true;
  }
  v.support = static_cast<double>(v.supported) / static_cast<double>(scan.size());
  const auto covered = std::count_if(cells.begin(), cells.end(), [](auto& c) { return c.second; });
  v.coverage =
      cells.empty() ? 0.0 : static_cast<double>(covered) / static_cast<double>(cells.size());
  v.rmse = v.supported ? std::sqrt(sum_sq / v.supported) : 0.0;
  v.residual_sigma = registration::core_sigma(agreeing, 3 * config.distance, config.distance / 3);
  v.violation =
      free_space_violation(scan, scan_normals, origins, T_map_scan, occupancy, config.free_space);
  const double free_factor = std::max(0.0, 1.0 - config.free_space_weight * v.violation);
  // Support counts points; coverage guards against a pose that fits one wall of the scan
  // perfectly and leaves the rest floating.
  v.score = v.support * std::sqrt(v.coverage) * free_factor;
  return v;
}

}  // namespace adit::localize
