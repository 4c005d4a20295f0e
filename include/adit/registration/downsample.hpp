#pragma once
// Downsampling: isolated-point (mist/dust) removal, then one point per occupied cell.
//
// Cells are either the leaves of an octree at level L over the bounding cube of the
// points left after isolated-point removal
// (Baek et al., Sensors 2022: cell edge = cube edge / 2^L) or voxels of a given edge on a
// grid anchored at the frame's origin (so two clouds in one frame share the grid). In
// each occupied cell the point nearest the cell's centre is kept (ties: lowest index).
// The result is independent of the input order up to such exact ties and is sorted by
// cell key (lexicographic in the integer cell coordinates x, then y, then z).

#include <cstdint>
#include <vector>

#include "adit/registration/types.hpp"

namespace adit::registration {

/// A point is isolated (mist, dust) when fewer than `min_neighbors` other points lie
/// strictly within `radius` of it. The defaults suit raw or lightly thinned clouds that
/// are to become 0.5 m voxels: a surface sampled at <= 0.2 m spacing has >= 15 points in
/// a 0.5 m ball, a sparse mist point has 0-2. Do not apply it to a cloud that is already
/// at voxel spacing (its surface points have few neighbours within one voxel).
struct IsolatedPointConfig {
  bool enabled = true;
  float radius = 0.5f;    ///< m
  int min_neighbors = 4;  ///< other points within radius needed to keep a point
  int num_threads = 2;    ///< threads counting neighbours, >= 1 (the result does not depend on it)
};

enum class CellMode : std::uint8_t {
  voxel,   ///< cubic voxels of edge `voxel_size`, grid anchored at (0, 0, 0)
  octree,  ///< octree leaves at `octree_level` over the bounding cube
};

struct DownsampleConfig {
  CellMode mode = CellMode::voxel;
  float voxel_size = 0.5f;  ///< m, voxel mode (the paper's 0.5 m)
  int octree_level = 8;     ///< octree mode: cell edge = cube edge / 2^level, 0..20
  /// Octree mode: the bounding cube is centred on the bounding box, its edge the box's
  /// largest extent times (1 + cube_expand) (as Open3D's octree), so no point lies on the
  /// cube's far faces.
  double cube_expand = 0.01;
  IsolatedPointConfig isolated;  ///< applied before downsampling
};

struct DownsampleResult {
  Points points;             ///< kept points, sorted by cell key
  std::vector<int> indices;  ///< input index of each kept point (to carry attributes)
  double cell_size = 0.0;    ///< m, edge of the cells used
  Eigen::Vector3d grid_origin = Eigen::Vector3d::Zero();  ///< m, corner of cell (0, 0, 0)
  int num_isolated = 0;                                   ///< points dropped as isolated
};

/// Indices (ascending) of the points that are not isolated.
std::vector<int> non_isolated_indices(const Points& points, const IsolatedPointConfig& config);

/// Isolated-point removal (if enabled), then one point per occupied cell.
/// Throws std::invalid_argument on non-finite points or invalid parameters.
DownsampleResult downsample(const Points& points, const DownsampleConfig& config = {});

/// At most `cap` of the points: every (n / cap)-th, in their order (a downsampled cloud is in
/// cell order, so the subset stays spread over it); all of them when cap <= 0 or n <= cap.
Points evenly_spaced(const Points& points, int cap);

}  // namespace adit::registration
