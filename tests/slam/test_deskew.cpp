#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "adit/slam/deskew.hpp"
#include "slam_fixtures.hpp"

namespace adit::slam {
namespace {

TEST(Deskew, TwistRoundTrip) {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
  A.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
  A.translation() << 1, 2, 3;
  Eigen::Isometry3d B = A;
  B.linear() = A.linear() * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  B.translation() += A.linear() * Eigen::Vector3d(0.5, 0.02, 0.0);
  const Twist tw = twist_between(A, B, 0.1);
  const Eigen::Isometry3d C = A * twist_exp(tw, 0.1);
  EXPECT_LT((C.matrix() - B.matrix()).norm(), 1e-9);
  EXPECT_NEAR(tw.angular.z(), 0.5, 1e-9);
}

TEST(Deskew, DistortedSimulatedFrameIsUndistortedWithinNoise) {
  // Exact ranges (no noise): deskewed points must match the points seen from the pose at
  // the reference time to well under the VLP-16's 2 cm range noise.
  const auto run = testing::simulate_run("regular_drift", 10, 60, 5, {.noise = false});
  std::size_t k = 0;
  while (k + 1 < run->times.size() && run->times[k] < 6.0) ++k;  // cruising at 5 m/s
  const PointCloud& f = run->frames[k];
  ASSERT_GT(f.size(), 10000u);
  const double t0 = run->times[k];
  const Eigen::Isometry3d T0 = run->trajectory.at(t0).isometry();
  const Eigen::Isometry3d T1 = run->trajectory.at(t0 + 0.1).isometry();
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : f.points) pts.push_back(p.cast<double>());
  const auto out = deskew(pts, f.time, t0, twist_between(T0, T1, 0.1));
  // Points within 20 m (beyond, the vehicle's 0.3 deg yaw sway, which no constant twist
  // models, moves points by more than the noise).
  double raw = 0, fixed = 0;
  std::vector<double> errors;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].norm() > 20.0) continue;
    const Eigen::Vector3d truth =
        T0.inverse() * (run->trajectory.at(f.time[i]).isometry() * pts[i]);
    raw += (truth - pts[i]).norm();
    fixed += (truth - out[i]).norm();
    errors.push_back((truth - out[i]).norm());
  }
  ASSERT_GT(errors.size(), 10000u);
  raw /= static_cast<double>(errors.size());
  fixed /= static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  EXPECT_GT(raw, 0.15);  // 5 m/s over a 0.1 s sweep: ~0.25 m mean distortion
  // Within the noise (range sigma 0.02 m): the vehicle's roll sway at 3 Hz is not a
  // constant twist, which leaves a few centimetres on the worst points.
  EXPECT_LT(fixed, 0.01);
  EXPECT_LT(errors[errors.size() * 95 / 100], 0.03);
  EXPECT_LT(errors[errors.size() * 99 / 100], 0.05);
}

TEST(Deskew, GyroTrackFollowsVibrationAConstantTwistCannot) {
  // The same cruising frame, all ranges, with the simulated IMU (noise and turn-on bias,
  // which is not removed here): the vehicle's 3 Hz pitch and roll shake turns the sensor by
  // up to ~0.9 deg within a sweep, which a constant twist averages away.
  const auto run = testing::simulate_run("regular_drift", 10, 60, 5, {.noise = false});
  std::size_t k = 0;
  while (k + 1 < run->times.size() && run->times[k] < 6.0) ++k;
  const PointCloud& f = run->frames[k];
  const double t0 = run->times[k];
  const Eigen::Isometry3d T0 = run->trajectory.at(t0).isometry();
  const Twist tw = twist_between(T0, run->trajectory.at(t0 + 0.1).isometry(), 0.1);
  const auto [lo, hi] = std::minmax_element(f.time.begin(), f.time.end());
  const RotationTrack track = integrate_rotation(run->imu, *lo, *hi, Eigen::Vector3d::Zero());
  ASSERT_GT(track.t.size(), 10u);  // 200 Hz over 0.1 s
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : f.points) pts.push_back(p.cast<double>());
  const auto by_twist = deskew(pts, f.time, t0, tw);
  const auto by_gyro = deskew(pts, f.time, t0, track, tw.linear);
  std::vector<double> e_twist, e_gyro;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d truth =
        T0.inverse() * (run->trajectory.at(f.time[i]).isometry() * pts[i]);
    e_twist.push_back((truth - by_twist[i]).norm());
    e_gyro.push_back((truth - by_gyro[i]).norm());
  }
  std::sort(e_twist.begin(), e_twist.end());
  std::sort(e_gyro.begin(), e_gyro.end());
  const auto q = [](const std::vector<double>& e, int pc) { return e[e.size() * pc / 100]; };
  std::printf("deskew error, constant twist / gyro track: p50 %.4f / %.4f m, p99 %.4f / %.4f m\n",
              q(e_twist, 50), q(e_gyro, 50), q(e_twist, 99), q(e_gyro, 99));
  EXPECT_LT(q(e_gyro, 99), 0.5 * q(e_twist, 99));
  EXPECT_LT(q(e_gyro, 50), 0.01);
  EXPECT_LT(q(e_gyro, 99), 0.03);
}

TEST(Deskew, RotationTrackIsExactForAConstantRate) {
  std::vector<ImuSample> imu;
  for (int i = 0; i <= 40; ++i)
    imu.push_back({0.005 * i, Eigen::Vector3d(0.1, -0.2, 0.5), Eigen::Vector3d::Zero()});
  const Eigen::Vector3d bias(0.01, 0.0, -0.02);
  const RotationTrack track = integrate_rotation(imu, 0.0123, 0.1877, bias);
  ASSERT_FALSE(track.t.empty());
  EXPECT_DOUBLE_EQ(track.t.front(), 0.0123);
  EXPECT_DOUBLE_EQ(track.t.back(), 0.1877);
  for (double t : {0.0123, 0.05, 0.0811, 0.1877, 0.3}) {
    const Eigen::Vector3d w =
        (Eigen::Vector3d(0.1, -0.2, 0.5) - bias) * (std::min(t, 0.1877) - 0.0123);
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(w.norm(), w.normalized()));
    EXPECT_LT(track.at(t).angularDistance(expected), 1e-12) << t;
  }
  EXPECT_TRUE(integrate_rotation({}, 0.0, 1.0, bias).t.empty());
  EXPECT_TRUE(integrate_rotation(imu, 1.0, 1.0, bias).t.empty());
}

TEST(Deskew, RejectsMismatchedTimes) {
  EXPECT_THROW(deskew({Eigen::Vector3d::Zero()}, {}, 0.0, Twist{}), std::invalid_argument);
  EXPECT_THROW(deskew({Eigen::Vector3d::Zero()}, {0.0}, 0.0, RotationTrack{}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace adit::slam
