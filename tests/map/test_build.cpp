// The pack pipeline on a synthetic drift: oriented normals, FPFH, occupancy, round trip.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include "adit/map/build.hpp"
#include "adit/map/package.hpp"

namespace {

using namespace adit;
namespace fs = std::filesystem;

const Eigen::Vector3d kSite{234000.0, 456000.0, -310.0};  // EPSG:5186 grid

// A 40 m straight drift along grid east: a 2.5 m radius tube sampled every ~0.1 m, with
// a niche (a box) on one side so that not every section is alike; and the mapping
// trajectory along its axis, a pose every 0.25 m (as a mapping run at walking speed).
struct Drift {
  PointCloud cloud;
  Trajectory trajectory;
};

Drift make_drift() {
  Drift d;
  d.cloud.origin = kSite + Eigen::Vector3d(0.25, -0.5, 0.0);  // not the package's origin
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 0.01f);
  for (float x = 0.f; x < 40.f; x += 0.1f) {
    for (float a = 0.f; a < 2.f * float(M_PI); a += 0.04f) {
      Eigen::Vector3f p(x, 2.5f * std::cos(a), 2.5f * std::sin(a));
      if (x > 18.f && x < 22.f && p.y() > 2.0f) p.y() = 4.0f;  // niche wall
      d.cloud.points.push_back(p + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
    }
  }
  const Eigen::Vector3d shift = d.cloud.origin;
  for (int i = 0; i <= 160; ++i) {
    TimedPose3 pose;
    pose.t = 0.1 * i;
    pose.T.translation() = shift + Eigen::Vector3d(0.25 * i, 0.0, 0.0);
    d.trajectory.poses.push_back(pose);
  }
  return d;
}

TEST(BuildMap, OrientsNormalsAndCarvesFreeSpace) {
  const Drift d = make_drift();
  map::BuildConfig c;
  c.downsample.voxel_size = 0.5f;
  std::vector<double> fractions;
  map::BuildStats stats;
  const map::MapContents m = map::build_map(
      d.cloud, d.trajectory, "EPSG:5186", c,
      [&](std::string_view, double f) { fractions.push_back(f); }, &stats);
  ASSERT_GT(m.points.size(), 1000u);
  EXPECT_EQ(m.normals.size(), m.points.size());
  EXPECT_EQ(static_cast<std::size_t>(m.features.cols()), m.points.size());
  EXPECT_EQ(stats.orientation, "trajectory (nearest pose)");
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_EQ(fractions.back(), 1.0);
  // The origin is whole metres, and offsets reproduce the grid coordinates.
  EXPECT_EQ(m.origin, m.origin.array().round().matrix());
  EXPECT_LT((m.origin - (d.cloud.origin + Eigen::Vector3d(20, 0, 0))).norm(), 1.5);
  // Every normal of the tube faces its axis (the sensor), i.e. inward.
  int inward = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const Eigen::Vector3d grid = m.origin + m.points[i].cast<double>();
    Eigen::Vector3d to_axis = d.cloud.origin - grid;
    to_axis.x() = 0.0;
    inward += m.normals[i].cast<double>().dot(to_axis.normalized()) > 0.5;
    EXPECT_NEAR(m.normals[i].norm(), 1.f, 1e-4f);
  }
  EXPECT_GT(inward, static_cast<int>(0.95 * m.points.size()));
  for (Eigen::Index i = 0; i < m.features.cols(); ++i) EXPECT_TRUE(m.features.col(i).allFinite());

  const fs::path p = fs::temp_directory_path() / "adit_test_map" / "drift.adm";
  fs::create_directories(p.parent_path());
  map::write_package(p, m);
  const map::MapPackage pkg(p);
  ASSERT_EQ(pkg.size(), m.points.size());
  EXPECT_EQ(std::memcmp(pkg.points().data(), m.points.data(), m.points.size() * 12), 0);
  EXPECT_EQ(std::memcmp(pkg.normals().data(), m.normals.data(), m.normals.size() * 12), 0);
  EXPECT_EQ(std::memcmp(pkg.features().data(), m.features.data(), m.features.size() * 4), 0);
  ASSERT_TRUE(pkg.has_occupancy());
  EXPECT_DOUBLE_EQ(pkg.occupancy_resolution(), 0.5);
  const auto to_map = [&](const Eigen::Vector3d& grid) {
    return Eigen::Vector3f((grid - pkg.origin()).cast<float>());
  };
  const Eigen::Vector3d axis = d.cloud.origin;
  EXPECT_EQ(pkg.occupancy_at(to_map(axis + Eigen::Vector3d(10.3, 0.2, 0.4))), map::Occupancy::free);
  EXPECT_EQ(pkg.occupancy_at(to_map(axis + Eigen::Vector3d(10.3, 0.0, 2.5))),
            map::Occupancy::occupied);
  EXPECT_EQ(pkg.occupancy_at(to_map(axis + Eigen::Vector3d(10.3, 0.0, 6.0))),
            map::Occupancy::unknown);  // inside the rock
}

TEST(BuildMap, WithoutTrajectoryOrientsTowardTheInterior) {
  const Drift d = make_drift();
  map::BuildStats stats;
  const map::MapContents m = map::build_map(d.cloud, {}, "EPSG:5186", {}, {}, &stats);
  EXPECT_EQ(stats.orientation, "interior");
  EXPECT_TRUE(m.viewpoints.empty());
  int inward = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    Eigen::Vector3d to_axis = d.cloud.origin - (m.origin + m.points[i].cast<double>());
    to_axis.x() = 0.0;
    inward += m.normals[i].cast<double>().dot(to_axis.normalized()) > 0.5;
  }
  EXPECT_GT(inward, static_cast<int>(0.9 * m.points.size()));
}

TEST(BuildMap, UsesPointTimesOnlyWhenTheyCoverTheTrajectory) {
  Drift d = make_drift();
  // Recorded when the sensor passed: poses advance 0.25 m every 0.1 s.
  for (const auto& p : d.cloud.points) d.cloud.time.push_back(p.x() / 2.5);
  map::BuildStats stats;
  map::MapContents m = map::build_map(d.cloud, d.trajectory, "EPSG:5186", {}, {}, &stats);
  EXPECT_EQ(stats.orientation, "trajectory (time)");
  int inward = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    Eigen::Vector3d to_axis = d.cloud.origin - (m.origin + m.points[i].cast<double>());
    to_axis.x() = 0.0;
    inward += m.normals[i].cast<double>().dot(to_axis.normalized()) > 0.5;
  }
  EXPECT_GT(inward, static_cast<int>(0.95 * m.points.size()));
  // A constant time field (as some writers leave it) is not trusted.
  std::fill(d.cloud.time.begin(), d.cloud.time.end(), 0.0);
  m = map::build_map(d.cloud, d.trajectory, "EPSG:5186", {}, {}, &stats);
  EXPECT_EQ(stats.orientation, "trajectory (nearest pose)");
}

TEST(BuildMap, RefusesAnEmptyCloud) {
  EXPECT_THROW(map::build_map(PointCloud{}, {}, "EPSG:5186"), std::invalid_argument);
}

}  // namespace
