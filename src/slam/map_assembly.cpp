#include "adit/slam/map_assembly.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

#include "adit/registration/downsample.hpp"
#include "adit/slam/voxel_hash.hpp"

namespace adit::slam {
namespace {

struct Cell {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  std::size_t views = 0;
  std::size_t last_keyframe = 0;
  std::size_t order = 0;  ///< first insertion, for a deterministic output order
  double t = 0;
};

}  // namespace

AssembledMap assemble_map(const std::vector<Keyframe>& kfs, const std::vector<Eigen::Isometry3d>& T,
                          const MapAssemblyConfig& c) {
  if (kfs.size() != T.size())
    throw std::invalid_argument("map assembly: one pose per keyframe needed");
  if (!(c.voxel_m > 0.001) || c.min_keyframes < 1 || !(c.isolated_radius_m > 0))
    throw std::invalid_argument("map assembly: voxel (> 1 mm), min keyframes, radius must be > 0");
  std::unordered_map<Eigen::Vector3i, Cell, VoxelHash> cells;
  for (std::size_t k = 0; k < kfs.size(); ++k)
    for (const auto& p : kfs[k].points) {
      const Eigen::Vector3d q = T[k] * p;
      auto [it, fresh] = cells.try_emplace((q / c.voxel_m).array().floor().cast<int>());
      Cell& cell = it->second;
      if (fresh) {
        cell.order = cells.size() - 1;
        cell.t = kfs[k].t;
      }
      cell.sum += q;
      ++cell.count;
      if (fresh || cell.last_keyframe != k) ++cell.views;
      cell.last_keyframe = k;
    }
  AssembledMap m;
  m.voxels = cells.size();
  std::vector<const Cell*> kept;
  for (const auto& [key, cell] : cells) {
    if (cell.views >= c.min_keyframes)
      kept.push_back(&cell);
    else
      ++m.single_view_removed;
  }
  std::sort(kept.begin(), kept.end(),
            [](const Cell* a, const Cell* b) { return a->order < b->order; });
  registration::Points pts;
  for (const Cell* cell : kept)
    pts.push_back((cell->sum / static_cast<double>(cell->count)).cast<float>());
  std::vector<int> keep(pts.size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = static_cast<int>(i);
  if (c.isolated_min_neighbors > 0 && !pts.empty())
    keep = registration::non_isolated_indices(
        pts, {true, static_cast<float>(c.isolated_radius_m), c.isolated_min_neighbors});
  m.isolated_removed = pts.size() - keep.size();
  for (int i : keep) {
    m.points.push_back(kept[static_cast<std::size_t>(i)]->sum /
                       static_cast<double>(kept[static_cast<std::size_t>(i)]->count));
    m.time.push_back(kept[static_cast<std::size_t>(i)]->t);
  }
  return m;
}

}  // namespace adit::slam
