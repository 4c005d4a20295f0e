#pragma once
// The roadway floor under a keyframe (GICP-SLAM's landmark): a RANSAC plane through the
// keyframe cloud's points below the sensor, near it, with a normal close to the sensor's up,
// refined by least squares over its inliers. Whether two keyframes stand on the same plane
// is decided locally (same_floor), so ramps and separate levels keep their own planes.

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "adit/slam/pose_graph.hpp"

namespace adit::slam {

struct FloorPlaneConfig {
  double below_m = 1.2;    ///< m, candidate points at least this far below the sensor
  double radius_m = 15.0;  ///< m, horizontal distance (a VLP-16 2.4 m up sees the floor from ~9 m)
  double max_tilt_rad = 0.35;     ///< normal within ~20 deg of the sensor's z
  double inlier_m = 0.05;         ///< m, RANSAC inlier distance
  int iterations = 200;           ///< RANSAC hypotheses
  std::size_t min_inliers = 60;   ///< fewer: no floor
  double min_inlier_share = 0.3;  ///< of the candidate points
  std::uint64_t seed = 1;
};

struct FloorPlane {
  Eigen::Vector4d plane = Eigen::Vector4d(0, 0, 1, 0);  ///< n.x + d = 0, n up (sensor frame)
  std::size_t inliers = 0;
  double rmse = 0;  ///< m, inlier distances
};

/// The floor in `points` (sensor frame, z up), or nothing when there is too little floor.
std::optional<FloorPlane> fit_floor_plane(const std::vector<Eigen::Vector3d>& points,
                                          const FloorPlaneConfig& config = {});

/// The plane n.x + d = 0 given in frame B expressed in frame A (T_A_B).
Eigen::Vector4d transform_plane(const Eigen::Isometry3d& T_A_B, const Eigen::Vector4d& plane);

struct SameFloorConfig {
  double max_angle_rad = 0.026;  ///< ~1.5 deg between the two normals
  double max_offset_m = 0.1;     ///< m, each sensor's floor foot point to the other's plane
};

/// Whether keyframes at T_world_a and T_world_b (their floor planes in their own frames)
/// stand on one plane.
bool same_floor(const Eigen::Isometry3d& T_world_a, const Eigen::Vector4d& plane_a,
                const Eigen::Isometry3d& T_world_b, const Eigen::Vector4d& plane_b,
                const SameFloorConfig& config = {});

/// Floor constraints between node i and each later node j <= i + window reached through an
/// unbroken chain of same-floor neighbours (a node without a floor breaks the chain) that
/// also stands on i's plane: each level, and each straight ramp, becomes one local
/// landmark plane, and no constraint crosses a change of grade.
std::vector<FloorConstraint> floor_constraints(
    const std::vector<Eigen::Isometry3d>& T_world_node,
    const std::vector<std::optional<Eigen::Vector4d>>& planes, std::size_t window,
    const SameFloorConfig& config = {});

}  // namespace adit::slam
