#pragma once
// A whole mapping run, in memory: the odometry frame by frame, keyframes, and at the end
// floor planes, loop closures (two rounds: on the odometry, then on the first optimized
// estimate; optionally FPFH place recognition in the first), the pose graph (optionally anchored on
// surveyed points) and the map. The world frame is the odometry frame (the first frame's sensor
// frame).

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "adit/cloud.hpp"
#include "adit/slam/floor_plane.hpp"
#include "adit/slam/gravity.hpp"
#include "adit/slam/keyframes.hpp"
#include "adit/slam/loop_closure.hpp"
#include "adit/slam/map_assembly.hpp"
#include "adit/slam/odometry.hpp"
#include "adit/slam/place_recognition.hpp"
#include "adit/slam/pose_graph.hpp"
#include "adit/trajectory.hpp"

namespace adit::slam {

struct MappingConfig {
  OdometryConfig odometry;
  KeyframeConfig keyframes;
  FloorPlaneConfig floor;
  SameFloorConfig same_floor;
  std::size_t floor_window = 8;  ///< keyframes a floor constraint may span
  /// Off by default: on a simulated curved drift they raised the vertical error.
  bool floor_constraints = false;
  GravityConfig gravity;
  bool gravity_priors = true;  ///< from the IMU, when there is one and no survey anchors
  LoopClosureConfig loops;
  int loop_rounds = 2;
  /// FPFH place recognition in the first loop round (after the distance rule), for loops
  /// the odometry drifted past the distance rule's reach. Off by default: on bench_mapping
  /// (332 m, 130 keyframes) it added 22-30 s to a back end of 5-12 s (odometry ~20 s).
  bool place_recognition = false;
  PlaceRecognitionConfig places;
  PoseGraphConfig graph;
  MapAssemblyConfig assembly;
  double odometry_sigma_m = 0.02;               ///< m, per edge, plus the share below
  double odometry_sigma_per_m = 0.005;          ///< m per m travelled
  double odometry_sigma_rad = 0.002;            ///< rad, per edge, plus the share below
  double odometry_sigma_rad_per_m = 0.001;      ///< rad per m travelled, roll and pitch
  double odometry_yaw_sigma_rad_per_m = 0.004;  ///< rad per m, yaw (heading drift dominates)
  double degenerate_inflation = 10.0;           ///< sigma factor along weak axes
};

/// A surveyed point: its position in the odometry frame (as picked in a first map) and
/// its surveyed position in the odometry frame's units after a rigid fit (see Mapper::finish).
struct SurveyedPoint {
  Eigen::Vector3d map = Eigen::Vector3d::Zero();
  Eigen::Vector3d grid = Eigen::Vector3d::Zero();
};

struct MappingResult {
  std::vector<OdometryFrame> frames;
  std::vector<Keyframe> keyframes;
  std::vector<Eigen::Isometry3d> odometry_poses;  ///< per keyframe
  std::vector<Eigen::Isometry3d> optimized_poses;
  Trajectory odometry_trajectory, trajectory;              ///< per frame, before and after
  std::vector<LoopResult> loops;                           ///< every candidate verified, all rounds
  double loop_error_before_m = 0, loop_error_after_m = 0;  ///< mean over accepted loops
  double loop_error_before_max_m = 0, loop_error_after_max_m = 0;
  std::size_t floors_found = 0, floor_constraints = 0, gravity_priors = 0, anchors = 0;
  PoseGraphResult graph;
  AssembledMap map;
  std::vector<DegenerateStretch> stretches;
  double odometry_seconds = 0, backend_seconds = 0;  ///< wall time
};

/// stage name, done, total.
using MappingProgress = std::function<void(const std::string&, std::size_t, std::size_t)>;

class Mapper {
 public:
  explicit Mapper(const MappingConfig& config = {}, std::vector<ImuSample> imu = {});
  /// One raw frame (sensor frame, optional per-point time) at `t` (s, increasing).
  void add_frame(const PointCloud& frame, double t);
  std::size_t frames() const { return odometry_.frames().size(); }
  /// Closes loops, optimizes and builds the map. `survey`: surveyed points (>= 3 to be
  /// used; their grid coordinates are fitted rigidly onto their map coordinates first, so
  /// only the shape of the survey constrains the graph). Throws std::invalid_argument when
  /// no frame was added or fewer than 3 survey points are given.
  MappingResult finish(const std::vector<SurveyedPoint>& survey = {},
                       const MappingProgress& progress = {});

 private:
  MappingConfig config_;
  Odometry odometry_;
  KeyframeBuilder keyframes_;
  std::vector<ImuSample> imu_;
  double odometry_seconds_ = 0;
};

}  // namespace adit::slam
