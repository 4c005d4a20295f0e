#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "adit/slam/metrics.hpp"
#include "adit/slam/odometry.hpp"
#include "slam_fixtures.hpp"

namespace adit::slam {
namespace {

using registration::PoseAxis;

struct Outcome {
  std::vector<OdometryFrame> frames;
  TrajectoryErrors errors;
  double degenerate_share = 0;
  Eigen::Vector3d final_error = Eigen::Vector3d::Zero();  ///< in the first pose's frame
};

Outcome run_odometry(const testing::SimRun& run, bool imu, const OdometryConfig& cfg = {}) {
  Odometry odo(cfg, imu ? run.imu : std::vector<ImuSample>{});
  for (std::size_t i = 0; i < run.frames.size(); ++i) odo.process(run.frames[i], run.times[i]);
  Outcome o;
  o.frames = odo.frames();
  Trajectory est, truth;
  for (const auto& f : o.frames) est.poses.push_back({f.t, f.T_odom_sensor});
  for (const auto& s : run.trajectory.samples()) truth.poses.push_back({s.t, s.isometry()});
  o.errors = trajectory_errors(est, truth, {10.0});
  std::size_t d = 0;
  for (const auto& f : o.frames) d += f.degenerate ? 1 : 0;
  o.degenerate_share = static_cast<double>(d) / static_cast<double>(o.frames.size());
  const Eigen::Isometry3d g0 = run.trajectory.at(o.frames.front().t).isometry();
  const Eigen::Isometry3d g1 = run.trajectory.at(o.frames.back().t).isometry();
  o.final_error = o.frames.back().T_odom_sensor.translation() - (g0.inverse() * g1).translation();
  return o;
}

// Along-axis error over the longest degenerate stretch: the estimate's advance from its
// first to its last frame against the truth's (the first pose is the identity in both, and
// the drift runs along x).
struct AlongAxis {
  double advance = 0, error = 0;  ///< m
};
AlongAxis along_axis(const Outcome& o, const testing::SimRun& run) {
  const auto stretches = degenerate_stretches(o.frames);
  if (stretches.empty()) return {};
  const auto& s = *std::max_element(stretches.begin(), stretches.end(),
                                    [](const DegenerateStretch& a, const DegenerateStretch& b) {
                                      return a.length_m < b.length_m;
                                    });
  const auto truth_x = [&](std::size_t k) { return run.trajectory.at(o.frames[k].t).position.x(); };
  const auto est_x = [&](std::size_t k) { return o.frames[k].T_odom_sensor.translation().x(); };
  AlongAxis a;
  a.advance = truth_x(s.last_frame) - truth_x(s.first_frame);
  a.error = est_x(s.last_frame) - est_x(s.first_frame) - a.advance;
  return a;
}

const testing::SimRun& curved() {
  static const auto run = testing::simulate_run("curved_drift", 50, 80);
  return *run;
}
// From 3 m off the drift's end face to 75 m: with returns limited to 30 m the face leaves
// the frames after ~27 m, and the rest is a featureless straight drift.
const testing::SimRun& straight() {
  static const auto run = testing::simulate_run("straight_featureless", 3, 75);
  return *run;
}
OdometryConfig short_range() {
  OdometryConfig c;
  c.max_range = 30.0;
  return c;
}

TEST(Odometry, TracksCurvedDriftWithoutImu) {
  const Outcome o = run_odometry(curved(), false);
  ASSERT_EQ(o.frames.size(), curved().frames.size());
  EXPECT_GT(o.errors.length_m, 25.0);
  EXPECT_LT(o.errors.ate_rmse_m, 0.15);
  EXPECT_LT(o.errors.final_error_m, 0.3);  // 1% of 30 m
  EXPECT_LT(o.degenerate_share, 0.1);      // a curve constrains every direction
}

TEST(Odometry, TracksCurvedDriftWithImu) {
  const Outcome o = run_odometry(curved(), true);
  EXPECT_LT(o.errors.ate_rmse_m, 0.1);
  EXPECT_LT(o.errors.final_error_m, 0.15);  // 0.5% of 30 m
  EXPECT_LT(o.degenerate_share, 0.1);
}

TEST(Odometry, PoseAtTheStampFollowsVibrationWithImu) {
  // The vehicle shakes at 3 Hz (0.5 deg): between the sweep's start (the stamp) and its
  // middle (where the points are registered) the turn is not the sweep's mean rate, and the
  // gyro track gives it. Rotation error at each stamp against the truth:
  const Outcome o = run_odometry(curved(), true);
  std::vector<double> err;
  const Eigen::Isometry3d g0 = curved().trajectory.at(o.frames.front().t).isometry();
  for (const auto& f : o.frames) {
    const Eigen::Matrix3d truth = (g0.inverse() * curved().trajectory.at(f.t).isometry()).linear();
    err.push_back(Eigen::AngleAxisd(truth.transpose() * f.T_odom_sensor.linear()).angle());
  }
  std::sort(err.begin(), err.end());
  const double p95 = err[err.size() * 95 / 100] * 180 / M_PI;
  std::printf("rotation error at the stamps, p95: %.3f deg\n", p95);
  EXPECT_LT(p95, 0.15);  // measured 0.105 deg; 0.182 deg from the sweep's mean rate
}

TEST(Odometry, FlagsStraightFeaturelessDriftAlongItsAxis) {
  const Outcome o = run_odometry(straight(), true, short_range());
  EXPECT_GT(o.degenerate_share, 0.4);
  std::size_t along = 0, flagged = 0;
  for (const auto& f : o.frames) {
    if (!f.degenerate) continue;
    ++flagged;
    for (auto a : f.weak_axes) along += a == PoseAxis::x ? 1 : 0;  // sensor x = drift axis
  }
  EXPECT_GT(static_cast<double>(along), 0.8 * static_cast<double>(flagged));
  const auto stretches = degenerate_stretches(o.frames);
  ASSERT_FALSE(stretches.empty());
  EXPECT_GT(stretches.back().length_m, 30.0);
  const AlongAxis a = along_axis(o, straight());
  std::printf("straight drift with IMU: along-axis error %.2f m over a %.1f m stretch\n", a.error,
              a.advance);
  // Issue 9 asks for 2%. Measured: 0.04 m over this 45 m stretch; 1.47 m (3.3%) while the
  // filter's update could still slide along a slightly tilted weak direction.
  EXPECT_GT(a.advance, 30.0);
  EXPECT_LT(std::abs(a.error), 0.02 * a.advance);
  EXPECT_LT(o.final_error.tail<2>().norm(), 0.3);
}

TEST(Odometry, StopAndGoInAFeaturelessDriftKeepsTheAxisWithImu) {
  // Two legs on the straight drift, 3-45 m and 45-75 m: the vehicle brakes from 5 m/s to a
  // stop where nothing fixes the axis and drives off again. Only the IMU sees that; the hold
  // of the steady velocity (held_velocity_sigma) must follow it as a manoeuvre, not undo it.
  const sim::MineLayout layout = testing::first_drift("straight_featureless", 3);
  std::vector<Eigen::Vector3d> first, second;
  testing::append_range(first, layout.drifts[0].centerline, 3, 45);
  second.push_back(first.back());
  testing::append_range(second, layout.drifts[0].centerline, 45.5, 75);
  const auto run = testing::simulate_legs(layout, {first, second}, 3);
  const Outcome o = run_odometry(*run, true, short_range());
  const AlongAxis a = along_axis(o, *run);
  std::printf("stop-and-go with IMU: along-axis error %.2f m over a %.1f m stretch\n", a.error,
              a.advance);
  EXPECT_GT(a.advance, 30.0);
  EXPECT_LT(std::abs(a.error), 0.02 * a.advance);
}

TEST(Odometry, StraightDriftWithoutImuDoesNotDiverge) {
  const Outcome o = run_odometry(straight(), false, short_range());
  EXPECT_GT(o.degenerate_share, 0.4);
  for (const auto& f : o.frames) ASSERT_TRUE(f.T_odom_sensor.matrix().allFinite());
  // Cross-axis stays tight; along the axis constant velocity can only hold what it had.
  EXPECT_LT(o.final_error.tail<2>().norm(), 0.3);
}

TEST(Odometry, TracksTheStartFromRest) {
  // 3 s standing 3 m off the drift's end face, then off at 1 m/s^2 with only the face to fix
  // the axis: deviations measured while standing still must not shrink the correspondence
  // threshold to its floor, or the prediction lags out of its reach in the first metres and
  // the odometry never leaves the start.
  testing::RunOptions wait;
  wait.motion.pause_s = 3.0;
  const auto run = testing::simulate_run("straight_featureless", 3, 30, 3, wait);
  const Outcome o = run_odometry(*run, false, short_range());
  const Eigen::Isometry3d g0 = run->trajectory.at(o.frames.front().t).isometry();
  std::size_t standing = 0;
  for (std::size_t i = 1; i < o.frames.size(); ++i) {
    const OdometryFrame& f = o.frames[i];
    const Eigen::Vector3d truth = (g0.inverse() * run->trajectory.at(f.t).isometry()).translation();
    if (truth.norm() < 0.01) {
      ++standing;
      EXPECT_EQ(f.threshold, short_range().initial_threshold) << "t = " << f.t;
    }
    if (truth.x() > 15.0) break;  // the face leaves the 30 m returns after ~27 m
    ASSERT_NEAR(f.T_odom_sensor.translation().x(), truth.x(), 0.3) << "t = " << f.t;
  }
  EXPECT_GT(standing, 20u);
}

TEST(Odometry, LocalMapStaysBounded) {
  OdometryConfig cfg;
  cfg.map.max_distance = 20.0;
  Odometry odo(cfg);
  const auto& run = curved();
  std::size_t most = 0;
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    odo.process(run.frames[i], run.times[i]);
    most = std::max(most, odo.map().num_points());
    const Eigen::Vector3d p = odo.frames().back().T_odom_sensor.translation();
    for (const auto& q : odo.map().points()) ASSERT_LT((q - p).norm(), 20.0 + 2.0);
  }
  EXPECT_GT(most, 1000u);
}

TEST(Odometry, RejectsBadInput) {
  Odometry odo;
  PointCloud c;
  c.points.push_back(Eigen::Vector3f(5, 0, 0));
  odo.process(c, 1.0);
  EXPECT_THROW(odo.process(c, 1.0), std::invalid_argument);
  c.time = {1.0, 2.0};
  EXPECT_THROW(odo.process(c, 2.0), std::invalid_argument);
  OdometryConfig bad;
  bad.max_range = 0.5;
  EXPECT_THROW(Odometry{bad}, std::invalid_argument);
  OdometryConfig hold;
  hold.held_velocity_sigma = -1.0;
  EXPECT_THROW(Odometry{hold}, std::invalid_argument);
  hold = {};
  hold.manoeuvre_window = std::nan("");
  EXPECT_THROW(Odometry{hold}, std::invalid_argument);
}

}  // namespace
}  // namespace adit::slam
