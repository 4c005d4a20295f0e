#pragma once
// The map from the keyframes at their optimized poses: every keyframe cloud into the world,
// one point per voxel (the centroid of what fell in it, so density is bounded), voxels
// seen by fewer than `min_keyframes` keyframes dropped (a moving object or a stray return
// is seen once; the rock is seen from many keyframes), then isolated points removed.

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "adit/slam/keyframes.hpp"

namespace adit::slam {

struct MapAssemblyConfig {
  double voxel_m = 0.1;            ///< m, map spacing
  std::size_t min_keyframes = 2;   ///< distinct keyframes that must see a voxel
  double isolated_radius_m = 0.4;  ///< m
  int isolated_min_neighbors = 3;  ///< other map points within the radius (0: keep all)
};

struct AssembledMap {
  std::vector<Eigen::Vector3d> points;  ///< world (the pose graph's frame)
  std::vector<double> time;             ///< s, time of the first keyframe that saw each point
  std::size_t voxels = 0;               ///< occupied before filtering
  std::size_t single_view_removed = 0;  ///< seen by too few keyframes
  std::size_t isolated_removed = 0;
};

/// Throws std::invalid_argument when the counts differ or the config is bad.
AssembledMap assemble_map(const std::vector<Keyframe>& keyframes,
                          const std::vector<Eigen::Isometry3d>& T_world_kf,
                          const MapAssemblyConfig& config = {});

}  // namespace adit::slam
