#include <gtest/gtest.h>

#include <cmath>

#include "adit/slam/motion_filter.hpp"

namespace adit::slam {
namespace {

// A filter moving along x at 5 m/s for 10 s with LiDAR fixes that say nothing along x, as
// in a featureless drift: its position is uncertain along x, tight across.
MotionFilter cruising_filter(const Eigen::Vector3d& weak_axis) {
  MotionFilter f(MotionFilterConfig{}, false, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  f.set_velocity({5, 0, 0});
  for (int k = 1; k <= 100; ++k) {
    f.predict(0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const Eigen::Matrix3d cov =
        1e-4 * Eigen::Matrix3d::Identity() + 2500.0 * weak_axis * weak_axis.transpose();
    f.update(f.position(), cov, {weak_axis});
  }
  return f;
}

// The drift's axis as one frame's registration sees it, 0.2 deg off in pitch (vibration,
// the map's own pitch error): a fix precise across that axis that says nothing along it.
const Eigen::Vector3d kTilted =
    Eigen::Vector3d(std::cos(0.2 * M_PI / 180), 0, std::sin(0.2 * M_PI / 180));

Eigen::Matrix3d weak_cov(const Eigen::Vector3d& u) {
  return 1e-4 * Eigen::Matrix3d::Identity() + 2500.0 * u * u.transpose();
}

TEST(MotionFilter, AHeldDirectionKeepsItsPrediction) {
  MotionFilter f = cruising_filter(Eigen::Vector3d::UnitX());
  const Eigen::Vector3d before = f.position();
  const Eigen::Vector3d v_before = f.velocity();
  // A fix 5 mm higher: across the tilted axis, and nothing along it.
  f.update(before + Eigen::Vector3d(0, 0, 0.005), weak_cov(kTilted), {kTilted});
  const Eigen::Vector3d step = f.position() - before;
  EXPECT_LT(std::abs(step.dot(kTilted)), 1e-6);
  EXPECT_LT(std::abs(f.velocity().dot(kTilted) - v_before.dot(kTilted)), 1e-6);
  // Across the axis the fix still counts.
  EXPECT_GT(step.z(), 0.001);
  EXPECT_LT(step.z(), 0.0051);
  EXPECT_LT(step.norm(), 0.0051);
}

TEST(MotionFilter, WithoutHoldingATiltedWeakDirectionSlidesAlongIt) {
  // The failure the hold prevents: the same fix explained by moving along the axis, where
  // the position is cheap to move, by 5 mm / tan(0.2 deg) = 1.4 m at most.
  MotionFilter f = cruising_filter(Eigen::Vector3d::UnitX());
  const Eigen::Vector3d before = f.position();
  f.update(before + Eigen::Vector3d(0, 0, 0.005), weak_cov(kTilted));
  EXPECT_GT(std::abs(f.position().x() - before.x()), 0.1);
}

TEST(MotionFilter, HeldDirectionsAreOrthonormalisedAndDuplicatesIgnored) {
  MotionFilter f = cruising_filter(Eigen::Vector3d::UnitX());
  const Eigen::Vector3d before = f.position();
  // x held twice (once not normalised), so only y and z take the fix.
  f.update(before + Eigen::Vector3d(1, 0.01, 0.01), 1e-4 * Eigen::Matrix3d::Identity(),
           {Eigen::Vector3d::UnitX(), 2.0 * Eigen::Vector3d::UnitX()});
  const Eigen::Vector3d step = f.position() - before;
  EXPECT_LT(std::abs(step.x()), 1e-9);
  EXPECT_GT(step.y(), 0.002);
  EXPECT_GT(step.z(), 0.002);
}

// An IMU filter cruising along x at 5 m/s with full fixes for 10 s, then `seconds` of fixes
// that hold x (a featureless drift) while the carrier accelerates by `true_accel(t)` and the
// IMU's increments carry `imu_accel(t)` (m/s^2 along x, t from the stretch's start). With
// `hold_sigma` > 0 each held frame also holds the velocity to the one before the stretch.
// Returns the filter; `truth_x` and `truth_v` get the true x and speed at the end.
MotionFilter imu_stretch(double seconds, double hold_sigma, double (*true_accel)(double),
                         double (*imu_accel)(double), double& truth_x, double& truth_v) {
  MotionFilter f(MotionFilterConfig{}, true, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  f.set_velocity({5, 0, 0});
  const double T = 0.1;
  truth_x = 0, truth_v = 5;
  for (int k = 1; k <= 100; ++k) {
    truth_x += 5 * T;
    f.predict(T, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    f.update({truth_x, 0, 0}, 1e-4 * Eigen::Matrix3d::Identity());
  }
  const Eigen::Vector3d v_ref = f.velocity();
  for (int k = 0; k < static_cast<int>(seconds / T); ++k) {
    const double t = k * T, a = true_accel(t), m = imu_accel(t);
    truth_x += truth_v * T + 0.5 * a * T * T;
    truth_v += a * T;
    f.predict(T, {0.5 * m * T * T, 0, 0}, {m * T, 0, 0});
    f.update({truth_x, 0, 0}, weak_cov(Eigen::Vector3d::UnitX()), {Eigen::Vector3d::UnitX()});
    if (hold_sigma > 0) f.hold_velocity({Eigen::Vector3d::UnitX()}, v_ref, hold_sigma);
  }
  return f;
}

double none(double) {
  return 0.0;
}
// A 0.075 deg drift in pitch: 9.81 x 0.0013 = 0.013 m/s^2 of gravity read as deceleration
// (the straight drift's seed 1 with IMU: its velocity fell 5.0 -> 4.56 m/s over 34 s).
double leak(double) {
  return -0.013;
}
double brake(double t) {  // 5 -> 3 m/s in 2 s, from the 5th second of the stretch
  return t >= 5 && t < 7 ? -1.0 : 0.0;
}

TEST(MotionFilter, HoldingTheVelocityTakesASlowFalseAccelerationForALeak) {
  double x = 0, v = 0;
  const MotionFilter free = imu_stretch(34, 0, none, leak, x, v);
  const double free_error = free.position().x() - x;
  const MotionFilter held = imu_stretch(34, 1.0, none, leak, x, v);
  const double held_error = held.position().x() - x;
  EXPECT_LT(free_error, -5.0);  // 0.5 x 0.013 x 34^2 = 7.5 m behind
  EXPECT_LT(std::abs(held_error), 1.0);
  EXPECT_LT(std::abs(held.velocity().x() - 5.0), 0.05);
  EXPECT_GT(held.correction().x(), 0.005);  // c has taken most of the leak (+0.013)
}

TEST(MotionFilter, HoldingTheVelocityLeavesTheImuAQuickChangeOfSpeed) {
  // One second into braking at 1 m/s^2 the estimate follows the IMU. Held for longer to the
  // old speed, it would drift back to it (after 3 s it keeps about two thirds of a 2 m/s
  // drop): Odometry moves the steady velocity along during a manoeuvre (test_odometry's
  // stop-and-go).
  double x = 0, v = 0;
  const MotionFilter held = imu_stretch(6, 1.0, brake, brake, x, v);
  EXPECT_NEAR(v, 4.0, 1e-9);
  EXPECT_LT(std::abs(held.velocity().x() - v), 0.15);
}

TEST(MotionFilter, HoldingTheVelocityNeedsAPositiveSigma) {
  MotionFilter f(MotionFilterConfig{}, true, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (double sigma : {0.0, -1.0, std::nan("")})
    EXPECT_THROW(f.hold_velocity({Eigen::Vector3d::UnitX()}, Eigen::Vector3d::Zero(), sigma),
                 std::invalid_argument);
}

}  // namespace
}  // namespace adit::slam
