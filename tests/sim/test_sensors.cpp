// Sensor models against the published figures (constants written here from the data
// sheets, not read from the simulator).

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "adit/sim/sensor.hpp"
#include "adit/sim/trajectory.hpp"
#include "sim_fixtures.hpp"

namespace adit::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Velodyne VLP-16 data sheet: 16 channels, +/-15 deg vertical in 2 deg steps, 0.2 deg
// horizontal resolution at 10 Hz (1800 firings per turn), 100 m range, ~300,000 pts/s
// single return (16 x 1800 x 10 = 288,000 firings/s).
TEST(Sensors, Vlp16MatchesDataSheet) {
  const SensorSpec& s = sensor("vlp16");
  EXPECT_DOUBLE_EQ(rays_per_second(s), 288000.0);
  EXPECT_DOUBLE_EQ(s.max_range_m, 100.0);
  const auto rays = frame_rays(s, 0.0);
  ASSERT_EQ(rays.size(), 16u * 1800u);  // one 0.1 s sweep
  std::set<long> elevations;
  for (const auto& r : rays)
    elevations.insert(std::lround(std::asin(r.direction.z()) / kDeg * 100));
  ASSERT_EQ(elevations.size(), 16u);
  long expected = -1500;
  for (long e : elevations) {
    EXPECT_NEAR(e, expected, 1);
    expected += 200;
  }
  // Consecutive firings of one beam are 0.2 deg apart in azimuth and 1/18000 s apart.
  const auto& a = rays[0];
  const auto& b = rays[16];
  const double daz = std::acos(
      std::clamp(double(Eigen::Vector2f(a.direction.x(), a.direction.y())
                            .normalized()
                            .dot(Eigen::Vector2f(b.direction.x(), b.direction.y()).normalized())),
                 -1.0, 1.0));
  EXPECT_NEAR(daz / kDeg, 0.2, 1e-3);
  EXPECT_NEAR(b.time_offset_s - a.time_offset_s, 0.1 / 1800, 1e-9);
  EXPECT_LT(rays.back().time_offset_s, 0.1);
}

// GeoSLAM ZEB-REVO: 43,200 points/s, 270 deg line (Hokuyo UTM-30LX: 40 lines/s of 1080
// points at 0.25 deg), head rotating at 0.5 Hz, 30 m range.
TEST(Sensors, ZebRevoMatchesDataSheet) {
  const SensorSpec& s = sensor("zeb_revo");
  EXPECT_DOUBLE_EQ(rays_per_second(s), 43200.0);
  EXPECT_DOUBLE_EQ(s.max_range_m, 30.0);
  const double period = 1.0 / s.frame_rate_hz;
  const auto rays = frame_rays(s, 3.0);
  EXPECT_NEAR(rays.size() / period, 43200.0, 1e-6);
  double max_angle = 0;
  for (const auto& r : rays) max_angle = std::max(max_angle, std::acos(double(r.direction.x())));
  EXPECT_NEAR(max_angle / kDeg, 135.0, 0.2);  // 270 deg line: 45 deg blind cone behind
  // Points of one line are 0.25 deg apart.
  const double step = std::acos(double(rays[100].direction.dot(rays[101].direction)));
  EXPECT_NEAR(step / kDeg, 0.25, 1e-3);
  // The scan plane turns 180 deg per second: compare the plane of line 0 with a line
  // 0.25 s (10 lines) later -> 45 deg.
  const auto plane = [&](std::size_t line) {
    const auto& r = rays[line * 1080 + 100];
    return std::atan2(double(r.direction.z()), double(r.direction.y()));
  };
  const double turned = std::remainder(plane(10) - plane(0), M_PI);
  EXPECT_NEAR(std::abs(turned) / kDeg, 45.0, 0.3);
}

// iPad Pro LiDAR via ARKit scene depth: 256 x 192 depth map at 60 Hz, ~5 m range,
// the wide camera's field of view (about 60 deg x 47 deg).
TEST(Sensors, IpadMatchesPublishedFigures) {
  const SensorSpec& s = sensor("ipad");
  EXPECT_DOUBLE_EQ(rays_per_second(s), 256.0 * 192.0 * 60.0);
  EXPECT_DOUBLE_EQ(s.max_range_m, 5.0);
  const auto rays = frame_rays(s, 0.0);
  ASSERT_EQ(rays.size(), 256u * 192u);
  double max_off_axis = 0;
  for (const auto& r : rays)
    max_off_axis = std::max(max_off_axis, std::acos(double(r.direction.x())));
  EXPECT_LT(max_off_axis / kDeg, 45.0);  // narrow: well inside a hemisphere
  EXPECT_GT(max_off_axis / kDeg, 30.0);
}

// Share of returns in a 4.5 m drift: every ray whose true distance is within the rated
// range returns (but for dropouts and grazing losses), no ray beyond it does.
TEST(Sensors, ReturnsWithinRangeInDrift) {
  testing::TestWorld tw(testing::straight_drift(60.0));
  for (const std::string name : {"vlp16", "zeb_revo", "ipad"}) {
    const SensorSpec& s = sensor(name);
    const double max_rated = name == "vlp16" ? 100.0 : name == "zeb_revo" ? 30.0 : 5.0;
    std::vector<Pose> still(3);
    for (std::size_t i = 0; i < 3; ++i) {
      still[i].t = double(i);
      still[i].position = {30.0, 0.0, 1.5};
      still[i].orientation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    }
    const SimTrajectory traj(still, 1.0);
    FrameEffects fx;
    fx.dust = fx.movers = false;
    const PointCloud f = simulate_frame(tw.world, s, traj, 0.5, fx, 11);
    std::size_t in_range = 0, beyond = 0;
    for (const auto& r : frame_rays(s, 0.5)) {
      const Eigen::Vector3d d = still[0].orientation * r.direction.cast<double>();
      const RayHit h = tw.caster->cast(still[0].position.cast<float>(), d.cast<float>(), 0, 1000);
      ASSERT_TRUE(h.hit) << "the capped drift is closed";
      (h.distance <= max_rated ? in_range : beyond)++;
    }
    const double share = double(f.size()) / double(in_range);
    EXPECT_GT(share, 1.0 - s.dropout_probability - 0.03) << name;
    EXPECT_LE(f.size(), in_range) << name;
    for (const auto& p : f.points) EXPECT_LE(p.norm(), max_rated + 0.1) << name;
    if (name == "vlp16") {
      EXPECT_GT(double(f.size()) / (16 * 1800), 0.95);
    }
    if (name == "ipad") {
      EXPECT_GT(beyond, 0u);  // looking along a drift, 5 m is short
    }
  }
}

}  // namespace
}  // namespace adit::sim
