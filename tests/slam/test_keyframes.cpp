#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adit/slam/floor_plane.hpp"
#include "adit/slam/keyframes.hpp"

namespace adit::slam {
namespace {

// A drift section around the sensor (sensor frame): floor 2.4 m below, walls at +-half_width.
std::vector<Eigen::Vector3d> drift_points(double half_width, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> n(0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 3000; ++i) {
    const double x = 8 * u(rng);
    pts.emplace_back(x, half_width * u(rng), -2.4 + n(rng));                    // floor
    pts.emplace_back(x, (i % 2 ? 1 : -1) * half_width + n(rng), 1.5 * u(rng));  // walls
  }
  return pts;
}

Eigen::Isometry3d at(double x, double yaw = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, 0, 0);
  return T;
}

TEST(Keyframes, LateralExtentIsTheDriftWidth) {
  EXPECT_NEAR(lateral_extent(drift_points(2.25, 1)), 4.5, 0.5);
  EXPECT_NEAR(lateral_extent(drift_points(5.0, 2)), 10.0, 1.1);
  EXPECT_EQ(lateral_extent({}), 0.0);
}

TEST(Keyframes, SpacingFollowsDistanceAndAdaptsToWidth) {
  KeyframeConfig c;  // 0.5 x width, clamped to [1, 4] m
  for (double half : {1.5, 5.0}) {
    KeyframeBuilder kb(c);
    const auto pts = drift_points(half, 3);
    for (int i = 0; i <= 300; ++i) kb.add(at(0.1 * i), 0.02 * i, pts, at(0.1 * i), {});
    const double spacing = std::clamp(0.5 * 2 * half, 1.0, 4.0);
    const auto& k = kb.keyframes();
    ASSERT_GT(k.size(), 2u);
    EXPECT_NEAR(static_cast<double>(k.size()), 30.0 / (spacing + 0.1) + 1, 1.5) << half;
    for (std::size_t i = 1; i < k.size(); ++i) {
      const double d =
          (k[i].T_odom_sensor.translation() - k[i - 1].T_odom_sensor.translation()).norm();
      EXPECT_GE(d, spacing - 1e-9);
      EXPECT_LT(d, spacing + 0.11);
      EXPECT_NEAR(k[i].path_m, 0.1 * static_cast<double>(k[i].frame), 1e-9);
    }
  }
}

TEST(Keyframes, RotationAndTimeStartKeyframes) {
  KeyframeConfig c;
  c.adapt_to_width = false;
  KeyframeBuilder turn(c);
  for (int i = 0; i <= 40; ++i) turn.add(at(0, 0.05 * i), 0.1 * i, {}, at(0, 0.05 * i), {});
  EXPECT_EQ(turn.keyframes().size(), 6u);  // 2 rad in steps of 0.35 rad -> every 7 frames
  KeyframeBuilder still(c);
  for (int i = 0; i <= 100; ++i) still.add(at(0), 0.25 * i, {}, at(0), {});
  EXPECT_EQ(still.keyframes().size(), 3u);  // 25 s at one keyframe per 10 s
}

TEST(Keyframes, CloudIsInTheKeyframeFrameAndFlagsDegeneracy) {
  KeyframeConfig c;
  c.adapt_to_width = false;
  KeyframeBuilder kb(c);
  const Eigen::Vector3d world(10, 1, 0.5);
  for (int i = 0; i < 10; ++i) {
    const Eigen::Isometry3d T = at(0.1 * i);
    const std::vector<registration::PoseAxis> weak =
        i == 5 ? std::vector{registration::PoseAxis::x} : std::vector<registration::PoseAxis>{};
    kb.add(T, 0.1 * i, {T.inverse() * world}, T, weak);
  }
  ASSERT_EQ(kb.keyframes().size(), 1u);
  const Keyframe& k = kb.keyframes()[0];
  ASSERT_GE(k.points.size(), 1u);
  for (const auto& p : k.points) EXPECT_LT((p - world).norm(), 1e-9);  // keyframe 0 at origin
  EXPECT_TRUE(k.degenerate);
  ASSERT_EQ(k.weak_axes.size(), 1u);
  EXPECT_THROW(KeyframeBuilder(KeyframeConfig{.distance_m = -1}), std::invalid_argument);
}

TEST(FloorPlane, FindsLevelAndRampFloors) {
  const auto pts = drift_points(2.25, 4);
  const auto f = fit_floor_plane(pts);
  ASSERT_TRUE(f.has_value());
  EXPECT_GT(f->plane.z(), 0.9999);
  EXPECT_NEAR(f->plane[3], 2.4, 0.01);
  EXPECT_LT(f->rmse, 0.02);
  // The same section pitched 7 deg: its plane in the sensor frame tilts by 7 deg.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(7 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<Eigen::Vector3d> tilted;
  for (const auto& p : pts) tilted.push_back(R * p);
  const auto g = fit_floor_plane(tilted);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(std::acos(g->plane.z()) * 180 / M_PI, 7.0, 0.1);
  // No floor when nothing lies below the sensor (the walls' upper parts only).
  std::vector<Eigen::Vector3d> walls;
  for (const auto& p : pts)
    if (p.z() > -1.0) walls.push_back(p);
  EXPECT_FALSE(fit_floor_plane(walls).has_value());
}

TEST(FloorPlane, SameFloorSeparatesGradesAndLevels) {
  const Eigen::Vector4d floor(0, 0, 1, 2.4);
  EXPECT_TRUE(same_floor(at(0), floor, at(2), floor));
  Eigen::Isometry3d lower = at(2);
  lower.translation().z() = -5;
  EXPECT_FALSE(same_floor(at(0), floor, lower, floor));
  Eigen::Isometry3d ramp = at(2);
  ramp.linear() = Eigen::AngleAxisd(7 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(same_floor(at(0), floor, ramp, floor));
}

}  // namespace
}  // namespace adit::slam
