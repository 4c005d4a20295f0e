#include "adit/localize/verification.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "adit/registration/parallel.hpp"
#include "adit/registration/surface_stats.hpp"

namespace adit::localize {
namespace {

// The scan is checked in this many fixed slices, whatever the thread count, and their sums
// are added in slice order: the result never depends on num_threads.
constexpr int kSlices = 8;

struct Slice {
  int supported = 0;
  double sum_sq = 0;
  std::vector<float> agreeing;  // distances within 3 bands of points whose normals agree
  std::vector<std::pair<std::uint64_t, bool>> cells;  // coverage cell of each point, supported
};

void check_slice(std::size_t begin, std::size_t end, const registration::Points& scan,
                 const registration::Normals& scan_normals, const Eigen::Isometry3f& T,
                 const registration::PointIndex& map, const registration::Normals& map_normals,
                 const VerificationConfig& config, Slice& out) {
  const float cos_max = static_cast<float>(std::cos(config.normal_angle_deg * M_PI / 180.0));
  const bool have_scan_normals = scan_normals.size() == scan.size();
  out.cells.reserve(end - begin);
  for (std::size_t i = begin; i < end; ++i) {
    out.cells.emplace_back(voxel_key(scan[i].cast<double>(), config.coverage_cell), false);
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
    if (dist <= 3 * config.distance) out.agreeing.push_back(dist);
    if (dist > config.distance) continue;
    ++out.supported;
    out.sum_sq += static_cast<double>(dist) * dist;
    out.cells.back().second = true;
  }
}

// Share of the coverage cells (keyed in the scan's own frame, as free_space.hpp keys voxels)
// with at least one supported point.
double coverage(std::vector<std::pair<std::uint64_t, bool>>& cells) {
  if (cells.empty()) return 0.0;
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  });
  std::size_t occupied = 0, covered = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0 && cells[i].first == cells[i - 1].first) continue;
    ++occupied;
    covered += cells[i].second;  // the supported entry of a cell sorts first
  }
  return static_cast<double>(covered) / static_cast<double>(occupied);
}

}  // namespace

Verification verify_hypothesis(const registration::Points& scan,
                               const registration::Normals& scan_normals, const RayOrigins& origins,
                               const Eigen::Isometry3d& T_map_scan,
                               const registration::PointIndex& map,
                               const registration::Normals& map_normals,
                               const OccupancyGrid& occupancy, const VerificationConfig& config) {
  Verification v;
  if (scan.empty()) return v;
  const Eigen::Isometry3f T = T_map_scan.cast<float>();
  std::vector<Slice> slices(kSlices);
  const std::size_t per = (scan.size() + kSlices - 1) / kSlices;
  registration::detail::parallel_chunks(kSlices, config.num_threads, [&](int s) {
    const std::size_t begin = std::min(scan.size(), static_cast<std::size_t>(s) * per);
    const std::size_t end = std::min(scan.size(), begin + per);
    check_slice(begin, end, scan, scan_normals, T, map, map_normals, config,
                slices[static_cast<std::size_t>(s)]);
  });
  double sum_sq = 0;
  std::vector<float> agreeing;
  std::vector<std::pair<std::uint64_t, bool>> cells;
  cells.reserve(scan.size());
  for (auto& s : slices) {
    v.supported += s.supported;
    sum_sq += s.sum_sq;
    agreeing.insert(agreeing.end(), s.agreeing.begin(), s.agreeing.end());
    cells.insert(cells.end(), s.cells.begin(), s.cells.end());
  }
  v.support = static_cast<double>(v.supported) / static_cast<double>(scan.size());
  v.coverage = coverage(cells);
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
