// The turn probe's start poses: each turns the fit about one scan axis through the scan's
// centroid, so the centroid stays where the fit put it and the scan's points at the given
// radius move by the given reach.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "adit/localize/turn_probe.hpp"

using namespace adit;

namespace {

Eigen::Isometry3d some_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(120.0, -35.0, 4.0);
  return T;
}

}  // namespace

TEST(TurnProbe, EachStartTurnsAboutOneScanAxisThroughTheCentroid) {
  const Eigen::Isometry3d T = some_pose();
  const Eigen::Vector3d centroid(6.0, 1.0, 0.5);
  const double radius = 5.0;
  const auto starts = localize::turn_starts(T, centroid, radius, {0.5, 1.0});
  ASSERT_EQ(starts.size(), 12u);  // 3 axes x 2 reaches x 2 signs

  std::set<int> axes_seen;
  for (const auto& S : starts) {
    EXPECT_LT(((S * centroid) - (T * centroid)).norm(), 1e-9);  // the centroid stays
    // The relative turn, in the scan frame, is about one of its axes.
    const Eigen::AngleAxisd turn(T.linear().transpose() * S.linear());
    const double angle = turn.angle();
    EXPECT_TRUE(std::abs(angle - 0.5 / radius) < 1e-9 || std::abs(angle - 1.0 / radius) < 1e-9)
        << angle;
    int axis = -1;
    for (int i = 0; i < 3; ++i)
      if (std::abs(std::abs(turn.axis()[i]) - 1.0) < 1e-9) axis = i;
    EXPECT_GE(axis, 0) << turn.axis().transpose();
    axes_seen.insert(axis);
    // A point at the radius, across the axis, moves by the reach.
    const Eigen::Vector3d across = turn.axis().unitOrthogonal() * radius;
    const double moved = ((S * (centroid + across)) - (T * (centroid + across))).norm();
    EXPECT_NEAR(moved, 2 * radius * std::sin(angle / 2), 1e-9);
    EXPECT_NEAR(moved, radius * angle, 0.01 * radius * angle);  // chord ~ arc
  }
  EXPECT_EQ(axes_seen.size(), 3u);
}

TEST(TurnProbe, NoStartsWithoutARadiusOrAReach) {
  const Eigen::Isometry3d T = some_pose();
  EXPECT_TRUE(localize::turn_starts(T, Eigen::Vector3d::Zero(), 0.0, {0.5}).empty());
  EXPECT_TRUE(localize::turn_starts(T, Eigen::Vector3d::Zero(), std::nan(""), {0.5}).empty());
  EXPECT_TRUE(localize::turn_starts(T, Eigen::Vector3d::Zero(), 4.0, {}).empty());
}
