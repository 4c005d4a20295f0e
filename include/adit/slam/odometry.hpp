#pragma once
// LiDAR(-inertial) odometry, frame by frame: range filter, deskew (per-point time and the
// predicted twist), voxel downsampling, scan-to-local-map point-to-plane registration from
// the motion prediction with an adaptive correspondence threshold (KISS-ICP's model
// deviation), degeneracy detection and response (frame_registration.hpp), the motion
// filter (constant velocity, or the IMU), and the bounded local map.
//
// The odometry frame is the sensor frame of the first frame (T_odom_sensor of frame 0 is
// the identity). Per-point times may be absolute or relative to the frame's timestamp: when
// their median lies within 1 s of the timestamp they are taken as absolute.

#include <Eigen/Geometry>
#include <deque>
#include <optional>
#include <vector>

#include "adit/cloud.hpp"
#include "adit/registration/information.hpp"
#include "adit/slam/frame_registration.hpp"
#include "adit/slam/imu.hpp"
#include "adit/slam/local_map.hpp"
#include "adit/slam/motion_filter.hpp"

namespace adit::slam {

struct OdometryConfig {
  LocalMapConfig map;  ///< voxel 0.5 m, 20 points a voxel, 60 m radius
  FrameRegistrationConfig registration;
  MotionFilterConfig motion;
  double min_range = 1.0;           ///< m, closer returns (the carrier) are dropped
  double max_range = 60.0;          ///< m
  double map_voxel_ratio = 0.5;     ///< points added to the map: voxel = ratio x map voxel
  double source_voxel_ratio = 1.0;  ///< points registered: voxel = ratio x map voxel
  double initial_threshold = 2.0;   ///< m, correspondence threshold before any statistics
  double min_threshold = 0.1;       ///< m
  double threshold_range = 10.0;    ///< m, lever arm that turns a rotation error into metres
  /// m, a frame's motion (same metric) below which its deviation does not feed the threshold
  double min_motion = 0.1;
  bool deskew = true;
  double measurement_inflation = 25.0;  ///< x the registration's own variance (correlated errors)
  double weak_variance = 100.0;         ///< m^2, position variance along held directions
  double gyro_bias_gain = 0.05;         ///< per frame, toward the registration's rotation
  /// With an IMU, a frame that holds a direction also holds the velocity along it to the
  /// steady velocity, to this sigma (m/s; 0: off; MotionFilter::hold_velocity). The steady
  /// velocity is the filter's at the last frame that held nothing, or during a manoeuvre
  /// (its velocity changed by more than `manoeuvre_speed_change` within `manoeuvre_window`)
  /// the current one. bench_slam, straight featureless drift, seeds 1-6 with IMU: the
  /// along-axis error over the degenerate stretch is 0.02-0.37% of it (0.05-3.6% without).
  double held_velocity_sigma = 1.0;
  double manoeuvre_speed_change = 0.3;  ///< m/s
  double manoeuvre_window = 2.0;        ///< s
  /// Without IMU: the angular rate used for prediction and deskewing is smoothed,
  /// w <- (1 - gain) w + gain w_last (gain 1 feeds each frame's rotation noise straight
  /// into the next deskew and oscillates).
  double angular_rate_gain = 0.3;
};

struct OdometryFrame {
  double t = 0;  ///< s, the frame's timestamp (the pose's time)
  Eigen::Isometry3d T_odom_sensor = Eigen::Isometry3d::Identity();
  bool degenerate = false;  ///< some direction was weak and held to the prediction
  std::vector<registration::PoseAxis> weak_axes;  ///< dominant axis of each held direction
  double min_eigenvalue = 0;  ///< smallest normalised eigenvalue at the prediction
  std::size_t points = 0;     ///< registered (downsampled) points
  std::size_t inliers = 0;
  double rmse = 0;       ///< m
  double threshold = 0;  ///< m, correspondence threshold used
  int iterations = 0;
  bool deskewed = false;
};

class Odometry {
 public:
  /// `imu`: samples sorted by time (empty: constant velocity). Throws std::invalid_argument
  /// on a bad config or unsorted IMU samples.
  explicit Odometry(const OdometryConfig& config = {}, std::vector<ImuSample> imu = {});

  /// Processes the next frame (sensor frame, optional per-point time), timestamp `t` (s,
  /// increasing). Throws std::invalid_argument when t does not increase or time has the
  /// wrong size.
  const OdometryFrame& process(const PointCloud& frame, double t);

  const std::vector<OdometryFrame>& frames() const { return frames_; }
  const LocalMap& map() const { return map_; }
  bool has_imu() const { return !imu_.empty(); }
  /// The last frame's points within the range limits, deskewed to the middle of its sweep,
  /// in the sensor frame at that time; last_points_pose() takes them into the odometry frame.
  const std::vector<Eigen::Vector3d>& last_points() const { return last_points_; }
  const Eigen::Isometry3d& last_points_pose() const { return points_pose_; }

 private:
  // The steps of process().
  Eigen::Isometry3d predict(double t, double dt, const Eigen::Isometry3d& T_prev);
  Eigen::Isometry3d deskew_sweep(std::vector<Eigen::Vector3d>& pts,
                                 const std::vector<double>& times, double t,
                                 const Eigen::Matrix3d& R_pred, OdometryFrame& out) const;
  Eigen::Isometry3d register_to_map(const std::vector<Eigen::Vector3d>& src,
                                    const Eigen::Isometry3d& T_prev,
                                    const Eigen::Isometry3d& T_pred,
                                    const Eigen::Isometry3d& mid_from_stamp, double t, double dt,
                                    OdometryFrame& out);
  double threshold() const;
  /// After a frame's update: the steady velocity and, with an IMU, its hold along `held`.
  void hold_steady_velocity(double t, const std::vector<Eigen::Vector3d>& held);
  /// Translation plus the chord a rotation sweeps at threshold_range, m.
  double motion_metric(const Eigen::Isometry3d& D) const;

  OdometryConfig config_;
  std::vector<ImuSample> imu_;
  LocalMap map_;
  std::vector<OdometryFrame> frames_;
  std::vector<Eigen::Vector3d> last_points_;
  Eigen::Isometry3d points_pose_ = Eigen::Isometry3d::Identity();
  std::optional<MotionFilter> filter_;
  Eigen::Vector3d angular_rate_ = Eigen::Vector3d::Zero();  ///< rad/s, body, last frame
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d steady_velocity_ = Eigen::Vector3d::Zero();       ///< see held_velocity_sigma
  std::deque<std::pair<double, Eigen::Vector3d>> recent_velocity_;  ///< over manoeuvre_window
  double deviation_sq_sum_ = 0;
  int deviation_count_ = 0;
  double frame_period_ = 0.1;  ///< s, the latest gap between frames
};

/// A run of consecutive degenerate frames.
struct DegenerateStretch {
  std::size_t first_frame = 0, last_frame = 0;
  double t0 = 0, t1 = 0;                     ///< s
  double length_m = 0;                       ///< distance travelled over the stretch
  std::vector<registration::PoseAxis> axes;  ///< weak axes seen in it
};

/// Stretches of at least `min_frames` degenerate frames (shorter gaps of up to
/// `max_gap` non-degenerate frames are bridged).
std::vector<DegenerateStretch> degenerate_stretches(const std::vector<OdometryFrame>& frames,
                                                    std::size_t min_frames = 3,
                                                    std::size_t max_gap = 2);

/// Distance travelled (sum of pose-to-pose steps), m.
double path_length(const std::vector<OdometryFrame>& frames);

}  // namespace adit::slam
