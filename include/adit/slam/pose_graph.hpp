#pragma once
// The mapping run's pose graph, optimized with Ceres: one node per keyframe (T_world_node),
// relative-pose edges (odometry weighted by their information, loop closures under a
// robust loss), floor-plane constraints between keyframes standing on the same local
// plane, gravity (roll/pitch) priors and surveyed anchor points.
//
// Edge residuals follow registration/information.hpp: the predicted T_from_to =
// T_world_from^-1 T_world_to against the measured one, translation of `to`'s origin in
// `from`'s axes (m) then a small rotation about `from`'s axes (rad), whitened by the edge's
// information (6x6, inverse covariance in m^-2 and rad^-2).

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "adit/registration/information.hpp"

namespace adit::slam {

struct PoseGraphEdge {
  std::size_t from = 0, to = 0;
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();
  registration::Matrix6d information = registration::Matrix6d::Identity();
  bool robust = false;  ///< loop closures: Cauchy loss
};

/// Node a and node b stand on one plane. Planes are n.x + d = 0 in each node's frame
/// (n unit, pointing up out of the floor).
struct FloorConstraint {
  std::size_t a = 0, b = 0;
  Eigen::Vector4d plane_a = Eigen::Vector4d(0, 0, 1, 0);
  Eigen::Vector4d plane_b = Eigen::Vector4d(0, 0, 1, 0);
};

/// The world's up direction seen in a node's frame (from the IMU's gravity). The world's
/// up itself is estimated with the poses (one unit vector shared by all priors, started
/// from the first prior's `up_in_world`; held there when the graph is anchored).
struct GravityPrior {
  std::size_t node = 0;
  Eigen::Vector3d up_in_node = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d up_in_world = Eigen::Vector3d::UnitZ();
};

/// A point fixed in a node's frame whose world position is known (surveyed).
struct AnchorPoint {
  std::size_t node = 0;
  Eigen::Vector3d point_in_node = Eigen::Vector3d::Zero();
  Eigen::Vector3d world = Eigen::Vector3d::Zero();
};

struct PoseGraphConfig {
  double loop_loss_scale = 1.0;          ///< Cauchy scale of loop residuals, in sigmas
  double floor_distance_sigma_m = 0.03;  ///< m
  double floor_normal_sigma_rad = 0.01;  ///< rad
  double gravity_sigma_rad = 0.02;       ///< rad
  double anchor_sigma_m = 0.03;          ///< m
  int max_iterations = 100;
  int num_threads = 2;
};

struct PoseGraphResult {
  std::vector<Eigen::Isometry3d> T_world_node;
  double initial_cost = 0, final_cost = 0;  ///< Ceres cost (half the squared whitened sum)
  int iterations = 0;
  bool converged = false;
  std::string message;  ///< Ceres' termination message
  /// RMS whitened residual per constraint kind after optimization (0 when none).
  double odometry_rms = 0, loop_rms = 0, floor_rms = 0, gravity_rms = 0, anchor_rms = 0;
  Eigen::Vector3d up_world = Eigen::Vector3d::UnitZ();  ///< estimated with gravity priors
};

/// Optimizes from `initial` (one pose per node). Node 0 is held fixed unless there are at
/// least three anchors. Throws std::invalid_argument for an edge or constraint naming a
/// node that does not exist, a non-finite input, or an information matrix that is not
/// symmetric positive definite.
PoseGraphResult optimize_pose_graph(const std::vector<Eigen::Isometry3d>& initial,
                                    const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<FloorConstraint>& floors,
                                    const std::vector<GravityPrior>& gravity,
                                    const std::vector<AnchorPoint>& anchors,
                                    const PoseGraphConfig& config = {});

/// Residual of one edge at the given poses (translation m, rotation rad), unweighted.
registration::Vector6d edge_error(const Eigen::Isometry3d& T_world_from,
                                  const Eigen::Isometry3d& T_world_to, const PoseGraphEdge& edge);

}  // namespace adit::slam
