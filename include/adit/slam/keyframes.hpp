#pragma once
// Keyframes of a mapping run (GICP-SLAM / hdl_graph_slam style): a new keyframe when the
// sensor has moved `distance` or turned `rotation` or `time` has passed since the last one.
// The distance adapts to the drift's width (DLO): narrow drifts get denser keyframes. Each
// keyframe holds the points of the frames from it to the next keyframe, in its own sensor
// frame, one point per voxel.

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <unordered_map>
#include <vector>

#include "adit/registration/information.hpp"
#include "adit/slam/voxel_hash.hpp"

namespace adit::slam {

struct KeyframeConfig {
  double distance_m = 2.0;      ///< spacing when not adapted
  double rotation_rad = 0.35;   ///< ~20 deg
  double time_s = 10.0;         ///< s, even when standing still
  bool adapt_to_width = true;   ///< spacing = width_factor x drift width, clamped below
  double width_factor = 0.5;    ///< of the lateral extent (m per m)
  double min_distance_m = 1.0;  ///< m
  double max_distance_m = 4.0;  ///< m
  double voxel_m = 0.1;         ///< keyframe cloud spacing
  double max_range_m = 25.0;    ///< points farther than this stay out of the keyframe cloud
};

struct Keyframe {
  std::size_t frame = 0;  ///< index of the odometry frame that started it
  double t = 0;           ///< s
  Eigen::Isometry3d T_odom_sensor = Eigen::Isometry3d::Identity();  ///< odometry pose
  double path_m = 0;                    ///< distance travelled from the first keyframe
  double spacing_m = 0;                 ///< the distance threshold in force when it was made
  std::vector<Eigen::Vector3d> points;  ///< keyframe sensor frame
  bool degenerate = false;              ///< some frame of its segment was degenerate
  std::vector<registration::PoseAxis> weak_axes;  ///< weak axes seen in its segment
};

/// Lateral extent (m) of a frame: the spread of the points' sensor-frame y within 5 m
/// along x, 5th to 95th percentile; 0 when fewer than 20 points qualify.
double lateral_extent(const std::vector<Eigen::Vector3d>& points_sensor);

/// Builds keyframes frame by frame.
class KeyframeBuilder {
 public:
  explicit KeyframeBuilder(const KeyframeConfig& config = {});

  /// Adds one odometry frame: its pose, time, deskewed points (sensor frame at `T_points`,
  /// the odometry frame's pose of those points) and its degeneracy. Returns true when this
  /// frame started a new keyframe.
  bool add(const Eigen::Isometry3d& T_odom_sensor, double t,
           const std::vector<Eigen::Vector3d>& points, const Eigen::Isometry3d& T_points,
           const std::vector<registration::PoseAxis>& weak_axes);

  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  std::vector<Keyframe> take() { return std::move(keyframes_); }
  double spacing() const { return spacing_; }

 private:
  KeyframeConfig config_;
  std::vector<Keyframe> keyframes_;
  std::unordered_map<Eigen::Vector3i, char, VoxelHash> cells_;
  std::size_t frames_ = 0;
  double path_ = 0;
  double spacing_ = 0;
  std::optional<Eigen::Isometry3d> last_pose_;
};

}  // namespace adit::slam
