#pragma once
// The map's surface as cells of a voxel grid, each holding the plane its points lie on
// (their centroid and mean normal). Two questions are cheap: does a point land on mapped
// surface that faces as it does, and how close to that surface's plane it lies. The drift
// search asks them of thousands of candidate poses, where a k-d tree query per point
// would cost too much.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "adit/registration/types.hpp"

namespace adit::localize {

/// Built once per map; lookups are const and thread-safe.
class SurfaceCells {
 public:
  SurfaceCells() = default;
  SurfaceCells(const registration::Points& points, const registration::Normals& normals,
               double voxel);

  /// Whether p lands in a cell whose surface faces as n does (cosine at least min_cos).
  bool agrees(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double min_cos) const;

  /// 1 - (d / voxel)², d the distance from p to the plane of the cell p lands in, when
  /// that cell faces as n does (cosine at least min_cos) and d is under a voxel; else 0.
  /// Summed over a scan's points it rises as the scan settles onto the surface.
  double support(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double min_cos) const;

 private:
  struct Plane {
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  };
  const Plane* facing(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double min_cos) const;
  const Plane* find(std::uint64_t key) const;

  double voxel_ = 1.0;
  // Open addressing with linear probing, at most half full: the drift search looks up
  // millions of cells a query.
  std::vector<std::uint64_t> keys_;  // kEmpty where no cell
  std::vector<Plane> planes_;
  std::uint64_t mask_ = 0;
};

}  // namespace adit::localize
