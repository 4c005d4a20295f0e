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

}  // namespace
}  // namespace adit::slam
