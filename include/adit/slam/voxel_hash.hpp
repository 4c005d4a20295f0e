#pragma once
// Hash of an integer voxel coordinate (the spatial hash of Teschner et al., 2003), for the
// front end's std::unordered_map / std::unordered_set keyed by Eigen::Vector3i.

#include <Eigen/Core>
#include <cstddef>

namespace adit::slam {

struct VoxelHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    return (static_cast<std::size_t>(k.x()) * 73856093u) ^
           (static_cast<std::size_t>(k.y()) * 19349669u) ^
           (static_cast<std::size_t>(k.z()) * 83492791u);
  }
};

}  // namespace adit::slam
