#include "adit/registration/downsample.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "adit/registration/parallel.hpp"

namespace adit::registration {
namespace {

constexpr int kKeyBits = 21;  // per axis; cell coordinates in [0, 2^21)
constexpr std::int64_t kMaxCells = std::int64_t{1} << kKeyBits;
constexpr std::size_t kIsolatedChunk = 8192;  // points per task of the neighbour count

struct Grid {
  Eigen::Vector3d origin;  // corner of cell (0, 0, 0)
  double edge = 0.0;
  std::int64_t max_coord = kMaxCells - 1;  // clamp (octree: 2^L - 1)
};

Grid voxel_grid(const Points& points, double voxel) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  Grid grid;
  grid.edge = voxel;
  grid.origin = (lo / voxel).array().floor().matrix() * voxel;
  const Eigen::Vector3d span = ((hi - grid.origin) / voxel).array().floor();
  if (span.maxCoeff() >= static_cast<double>(kMaxCells)) {
    throw std::invalid_argument(
        "downsample: cloud extent / voxel_size exceeds 2^21 cells per axis");
  }
  return grid;
}

Grid octree_grid(const Points& points, int level, double expand) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double extent = (hi - lo).maxCoeff();
  Grid grid;
  grid.origin = centre.array() - 0.5 * extent;
  const double cube = extent > 0.0 ? extent * (1.0 + expand) : 1.0;
  grid.edge = cube / static_cast<double>(std::int64_t{1} << level);
  grid.max_coord = (std::int64_t{1} << level) - 1;
  return grid;
}

void require_finite(const Points& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument("downsample: point " + std::to_string(i) + " is not finite");
    }
  }
}

struct Entry {
  std::uint64_t key;
  double distance;  // squared, to the cell centre
  int index;
};

}  // namespace

std::vector<int> non_isolated_indices(const Points& points, const IsolatedPointConfig& config) {
  if (!(config.radius > 0.f) || config.min_neighbors < 0 || config.num_threads < 1) {
    throw std::invalid_argument(
        "isolated-point removal: radius must be > 0, min_neighbors >= 0, threads >= 1");
  }
  require_finite(points);
  std::vector<int> kept;
  if (points.empty()) return kept;

  // Hash grid of cells with edge `radius`: a point's neighbours within the radius lie in
  // its own and the 26 adjacent cells. Counting stops at min_neighbors.
  const Grid grid = voxel_grid(points, config.radius);
  const auto coord = [&](const Eigen::Vector3f& p) {
    return ((p.cast<double>() - grid.origin) / grid.edge).array().floor().cast<std::int64_t>();
  };
  const auto pack = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x) << (2 * kKeyBits)) |
           (static_cast<std::uint64_t>(y) << kKeyBits) | static_cast<std::uint64_t>(z);
  };
  // Points grouped by cell (a counting sort: cells in hash order, points ascending within).
  std::vector<std::uint64_t> keys(points.size());
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::size_t>> cells;
  cells.reserve(points.size() / 4 + 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto c = coord(points[i]);
    keys[i] = pack(c[0], c[1], c[2]);
    ++cells[keys[i]].second;
  }
  std::size_t offset = 0;
  for (auto& [key, range] : cells) {
    range.first = offset;
    offset += range.second;
    range.second = range.first;  // the fill cursor; the range's end once filled
  }
  Points sorted(points.size());
  std::vector<int> order(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t k = cells[keys[i]].second++;
    sorted[k] = points[i];
    order[k] = static_cast<int>(i);
  }
  // The point's own cell first: in a dense cloud it alone holds min_neighbors, and the
  // 26 lookups of the adjacent cells are skipped.
  std::vector<std::array<std::int64_t, 3>> offsets{{0, 0, 0}};
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        if (dx != 0 || dy != 0 || dz != 0) offsets.push_back({dx, dy, dz});
  const float r2 = config.radius * config.radius;
  std::vector<std::uint8_t> keep(points.size(), 0);
  const auto count_neighbors = [&](std::size_t k) {
    const auto c = coord(sorted[k]);
    int count = 0;
    for (const auto& o : offsets) {
      const std::int64_t x = c[0] + o[0], y = c[1] + o[1], z = c[2] + o[2];
      if (x < 0 || y < 0 || z < 0 || x >= kMaxCells || y >= kMaxCells || z >= kMaxCells) continue;
      const auto it = cells.find(pack(x, y, z));
      if (it == cells.end()) continue;
      for (std::size_t m = it->second.first; m < it->second.second; ++m) {
        if (m != k && (sorted[m] - sorted[k]).squaredNorm() < r2 &&
            ++count >= config.min_neighbors) {
          return count;
        }
      }
    }
    return count;
  };
  const int chunks = static_cast<int>((sorted.size() + kIsolatedChunk - 1) / kIsolatedChunk);
  detail::parallel_chunks(chunks, config.num_threads, [&](int chunk) {
    const std::size_t begin = static_cast<std::size_t>(chunk) * kIsolatedChunk;
    const std::size_t end = std::min(sorted.size(), begin + kIsolatedChunk);
    for (std::size_t k = begin; k < end; ++k)
      if (count_neighbors(k) >= config.min_neighbors) keep[static_cast<std::size_t>(order[k])] = 1;
  });
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (keep[i]) kept.push_back(static_cast<int>(i));
  }
  return kept;
}

DownsampleResult downsample(const Points& points, const DownsampleConfig& config) {
  require_finite(points);
  if (config.mode == CellMode::voxel && !(config.voxel_size > 0.f)) {
    throw std::invalid_argument("downsample: voxel_size must be > 0");
  }
  if (config.mode == CellMode::octree && (config.octree_level < 0 || config.octree_level > 20)) {
    throw std::invalid_argument("downsample: octree_level must be in 0..20, got " +
                                std::to_string(config.octree_level));
  }
  if (!(config.cube_expand >= 0.0)) {
    throw std::invalid_argument("downsample: cube_expand must be >= 0");
  }

  DownsampleResult result;
  std::vector<int> candidates;
  if (config.isolated.enabled) {
    candidates = non_isolated_indices(points, config.isolated);
  } else {
    candidates.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) candidates[i] = static_cast<int>(i);
  }
  result.num_isolated = static_cast<int>(points.size() - candidates.size());
  if (candidates.empty()) return result;

  Points kept_points;
  kept_points.reserve(candidates.size());
  for (int i : candidates) kept_points.push_back(points[i]);
  const Grid grid = config.mode == CellMode::voxel
                        ? voxel_grid(kept_points, config.voxel_size)
                        : octree_grid(kept_points, config.octree_level, config.cube_expand);
  result.cell_size = grid.edge;
  result.grid_origin = grid.origin;

  // One pass keeps each cell's point nearest its centre (the lowest index among equals:
  // candidates ascend); the cells are then emitted in key order.
  std::unordered_map<std::uint64_t, Entry> cells;
  cells.reserve(candidates.size() / 4 + 1);
  for (int i : candidates) {
    const Eigen::Vector3d rel = (points[i].cast<double>() - grid.origin) / grid.edge;
    std::uint64_t key = 0;
    Eigen::Vector3d centre;
    for (int d = 0; d < 3; ++d) {
      const auto c = std::clamp(static_cast<std::int64_t>(std::floor(rel[d])), std::int64_t{0},
                                grid.max_coord);
      key = (key << kKeyBits) | static_cast<std::uint64_t>(c);
      centre[d] = static_cast<double>(c) + 0.5;
    }
    const Entry e{key, (rel - centre).squaredNorm(), i};
    auto [it, inserted] = cells.try_emplace(key, e);
    if (!inserted && e.distance < it->second.distance) it->second = e;
  }
  std::vector<Entry> kept;
  kept.reserve(cells.size());
  for (const auto& [key, e] : cells) kept.push_back(e);
  std::sort(kept.begin(), kept.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  result.indices.reserve(kept.size());
  result.points.reserve(kept.size());
  for (const auto& e : kept) {
    result.indices.push_back(e.index);
    result.points.push_back(points[e.index]);
  }
  return result;
}

Points evenly_spaced(const Points& points, int cap) {
  if (cap <= 0 || points.size() <= static_cast<std::size_t>(cap)) return points;
  Points out;
  out.reserve(static_cast<std::size_t>(cap));
  const double step = static_cast<double>(points.size()) / cap;
  for (int i = 0; i < cap; ++i) out.push_back(points[static_cast<std::size_t>(i * step)]);
  return out;
}

}  // namespace adit::registration
