#pragma once
// A 3-D nearest-neighbour index over a fixed set of points (a FLANN single kd-tree
// behind an Eigen-only interface). Built once, then queried from any number of threads:
// every query is const and allocates only its own result storage.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

#include "adit/registration/types.hpp"

namespace adit::registration {

struct PointIndexConfig {
  int leaf_max_size = 10;  ///< points per kd-tree leaf
};

/// One neighbour: index into the indexed points and squared distance in m^2.
struct Neighbor {
  int index = -1;
  float squared_distance = std::numeric_limits<float>::infinity();
  bool found() const { return index >= 0; }
};

class PointIndex {
 public:
  /// Copies `points`; throws std::invalid_argument when empty or non-finite.
  explicit PointIndex(Points points, const PointIndexConfig& config = {});
  ~PointIndex();
  PointIndex(PointIndex&&) noexcept;
  PointIndex& operator=(PointIndex&&) noexcept;
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  std::size_t size() const { return points_.size(); }
  const Points& points() const { return points_; }

  /// The nearest point within `max_distance` (m), or a Neighbor with index -1.
  Neighbor nearest(const Eigen::Vector3f& query,
                   float max_distance = std::numeric_limits<float>::infinity()) const;

  /// The k nearest points (sorted by distance), at most size().
  void knn(const Eigen::Vector3f& query, int k, std::vector<Neighbor>& out) const;

  /// Every point within `radius` (m), sorted by distance; at most `max_neighbors` of the
  /// nearest ones when max_neighbors > 0.
  void radius(const Eigen::Vector3f& query, float radius, std::vector<Neighbor>& out,
              int max_neighbors = 0) const;

 private:
  struct Impl;
  Points points_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit::registration
