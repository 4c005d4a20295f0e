#pragma once
// The odometry's local map: a voxel hash of registered points in the odometry frame, with a
// plane normal per voxel (PCA over the voxel's 3x3x3 neighbourhood), bounded by dropping
// voxels farther than `max_distance` from the latest sensor position and by capping the
// points per voxel. Nearest-neighbour queries look at the 27 voxels around the query.

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace adit::slam {

struct LocalMapConfig {
  double voxel_size = 0.5;        ///< m
  int max_points_per_voxel = 20;  ///< further points of a full voxel are dropped
  double max_distance = 60.0;     ///< m, voxels farther from the sensor are removed
  int min_normal_points = 6;      ///< fewer points in the neighbourhood -> no normal
};

struct MapMatch {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit; zero when the voxel has none
  double squared_distance = 0;
  bool found = false;
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapConfig& config = {});

  /// Adds points (odometry frame), refreshes the normals of the voxels touched, and drops
  /// voxels farther than max_distance from `sensor`.
  void add(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& sensor);

  /// The nearest map point within `max_distance` (m) among the 27 voxels around `p`.
  MapMatch nearest(const Eigen::Vector3d& p, double max_distance) const;

  bool empty() const { return voxels_.empty(); }
  std::size_t num_voxels() const { return voxels_.size(); }
  std::size_t num_points() const;
  std::vector<Eigen::Vector3d> points() const;
  const LocalMapConfig& config() const { return config_; }

 private:
  struct Key {
    std::int32_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return (static_cast<std::size_t>(k.x) * 73856093u) ^
             (static_cast<std::size_t>(k.y) * 19349669u) ^
             (static_cast<std::size_t>(k.z) * 83492791u);
    }
  };
  struct Voxel {
    std::vector<Eigen::Vector3d> points;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  };
  Key key(const Eigen::Vector3d& p) const;
  void refresh_normal(const Key& k);

  LocalMapConfig config_;
  std::unordered_map<Key, Voxel, KeyHash> voxels_;
};

}  // namespace adit::slam
