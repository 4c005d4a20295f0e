#include <gtest/gtest.h>

#include <cmath>

#include "adit/localize/free_space.hpp"
#include "adit/localize/verification.hpp"

using namespace adit::localize;
using adit::registration::Normals;
using adit::registration::PointIndex;
using adit::registration::Points;

namespace {

// Two parallel walls at y = 0 and y = 4 (a 4 m wide drift along x), sampled at 0.1 m.
Points drift_walls(Normals* normals = nullptr) {
  Points p;
  for (float x = 0; x <= 20; x += 0.1f)
    for (float z = 0; z <= 4; z += 0.1f) {
      p.emplace_back(x, 0.f, z);
      if (normals) normals->emplace_back(0.f, 1.f, 0.f);
      p.emplace_back(x, 4.f, z);
      if (normals) normals->emplace_back(0.f, -1.f, 0.f);
    }
  return p;
}

// The drift's walls as a map, and scans cut from its 6 m piece between x = 6 and 12, in the
// scan's frame (x - 6), raised by `dz`.
struct WallMap {
  Normals map_normals;
  Points map = drift_walls(&map_normals);
  PointIndex index{map};
  OccupancyGrid grid{map, 0.5};
  Points scan;
  Normals scan_normals;
  void add_piece(float dz) {
    for (std::size_t i = 0; i < map.size(); ++i)
      if (map[i].x() > 6 && map[i].x() < 12) {
        scan.push_back(map[i] + Eigen::Vector3f(-6, 0, dz));
        scan_normals.push_back(map_normals[i]);
      }
  }
};

}  // namespace

TEST(OccupancyGrid, MarksVoxelsOfMapPoints) {
  const OccupancyGrid grid(drift_walls(), 0.5);
  EXPECT_TRUE(grid.occupied({5.0, 0.1, 1.0}));
  EXPECT_TRUE(grid.occupied({5.0, 4.1, 1.0}));
  EXPECT_FALSE(grid.occupied({5.0, 2.0, 1.0}));
  EXPECT_FALSE(grid.occupied({-3.0, 2.0, 1.0}));
}

TEST(FreeSpace, RaysInsideTheDriftPassAndRaysThroughItsWallDoNot) {
  const OccupancyGrid grid(drift_walls(), 0.5);
  // Both walls seen from a sensor in the middle of the drift (scan frame: sensor at 0).
  Points scan;
  for (float x = -5; x <= 5; x += 0.5f)
    for (float z = -1.5f; z <= 1.5f; z += 0.5f) {
      scan.emplace_back(x, -2.f, z);
      scan.emplace_back(x, 2.f, z);
    }
  RayOrigins origins;
  origins.positions = {Eigen::Vector3f::Zero()};
  Eigen::Isometry3d right = Eigen::Isometry3d::Identity();
  right.translation() = Eigen::Vector3d(10, 2, 2);
  // Without normals, grazing rays along the walls run through wall voxels near their end.
  Normals normals;
  for (const auto& p : scan) normals.emplace_back(0.f, p.y() < 0 ? 1.f : -1.f, 0.f);
  EXPECT_LT(free_space_violation(scan, normals, origins, right, grid), 0.02);
  // Shifted 3 m across, the sensor sits in the rock beside the drift and the rays to the
  // nearer "wall" cross the real wall at y = 0: about half the rays pass through rock.
  Eigen::Isometry3d wrong = right;
  wrong.translation().y() -= 3;
  const double v = free_space_violation(scan, normals, origins, wrong, grid);
  EXPECT_GT(v, 0.35);
  EXPECT_LT(v, 0.65);
}

TEST(FreeSpace, NoRayOriginsMeansNothingToTest) {
  const OccupancyGrid grid(drift_walls(), 0.5);
  EXPECT_EQ(
      free_space_violation({Eigen::Vector3f(1, 1, 1)}, {}, {}, Eigen::Isometry3d::Identity(), grid),
      0.0);
}

TEST(Verification, TruePoseScoresHighWrongPosesLow) {
  // Scan: a 6 m piece of both walls, offset copies of map points, seen from y = 2.
  WallMap w;
  w.add_piece(0.f);
  const auto& [map_normals, map, index, grid, scan, scan_normals] = w;
  RayOrigins origins;
  origins.positions = {Eigen::Vector3f(3, 2, 2)};
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(6, 0, 0);
  const auto good = verify_hypothesis(scan, scan_normals, origins, truth, index, map_normals, grid);
  EXPECT_GT(good.support, 0.95);
  EXPECT_GT(good.coverage, 0.95);
  EXPECT_LT(good.violation, 0.05);
  EXPECT_GT(good.score, 0.9);
  // Turned 90° about z: the scan's walls cross the drift.
  Eigen::Isometry3d turned = truth;
  turned.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  turned.translation() = Eigen::Vector3d(12, 0, 0);
  const auto bad = verify_hypothesis(scan, scan_normals, origins, turned, index, map_normals, grid);
  EXPECT_LT(bad.support, 0.05);
  // Turned 180° in this symmetric drift is a perfect fit: only asymmetric structure (or
  // the trajectory) can tell it from the truth, which is why the verdict compares scores.
  Eigen::Isometry3d flipped = truth;
  flipped.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).matrix();
  flipped.translation() = Eigen::Vector3d(12, 4, 0);
  EXPECT_GT(
      verify_hypothesis(scan, scan_normals, origins, flipped, index, map_normals, grid).support,
      0.95);
  // Shifted 0.3 m across the drift: points off the walls by more than the tight distance.
  Eigen::Isometry3d off = truth;
  off.translation().y() += 0.3;
  EXPECT_LT(verify_hypothesis(scan, scan_normals, origins, off, index, map_normals, grid).support,
            0.05);
}

TEST(Verification, CoverageCountsTheScansCellsThatHaveSupport) {
  // A 6 m piece of both walls, and the same piece 10 m below it (negative cell coordinates),
  // where the map has nothing: half the points and half the 2 m cells have support.
  WallMap w;
  w.add_piece(0.f);
  w.add_piece(-10.f);
  const auto& [map_normals, map, index, grid, scan, scan_normals] = w;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(6, 0, 0);
  const auto v = verify_hypothesis(scan, scan_normals, {}, truth, index, map_normals, grid);
  EXPECT_NEAR(v.support, 0.5, 0.01);
  EXPECT_NEAR(v.coverage, 0.5, 0.05);
  EXPECT_DOUBLE_EQ(v.score, v.support * std::sqrt(v.coverage));  // no ray origins: no violation
  // Moved 1 m off the walls, nothing has support: no covered cell, score 0.
  Eigen::Isometry3d off = truth;
  off.translation().y() += 1.0;
  const auto none = verify_hypothesis(scan, scan_normals, {}, off, index, map_normals, grid);
  EXPECT_EQ(none.supported, 0);
  EXPECT_EQ(none.coverage, 0.0);
  EXPECT_EQ(none.score, 0.0);
}

TEST(Verification, ResultDoesNotDependOnThreadCount) {
  // Partly supported (a piece above the map's walls too) and slightly off, so that every
  // figure is a sum over many points that are and are not supported.
  WallMap w;
  w.add_piece(0.f);
  w.add_piece(-10.f);
  const auto& [map_normals, map, index, grid, scan, scan_normals] = w;
  RayOrigins origins;
  origins.positions = {Eigen::Vector3f(3, 2, 2)};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(6, 0.08, 0);
  T.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()).matrix();
  VerificationConfig c;
  c.num_threads = 1;
  const auto one = verify_hypothesis(scan, scan_normals, origins, T, index, map_normals, grid, c);
  ASSERT_GT(one.supported, 0);
  ASSERT_LT(one.support, 0.5);
  for (const int threads : {2, 3, 8}) {
    c.num_threads = threads;
    const auto v = verify_hypothesis(scan, scan_normals, origins, T, index, map_normals, grid, c);
    EXPECT_EQ(v.supported, one.supported);
    EXPECT_EQ(v.score, one.score);
    EXPECT_EQ(v.rmse, one.rmse);
    EXPECT_EQ(v.coverage, one.coverage);
    EXPECT_EQ(v.residual_sigma, one.residual_sigma);
  }
}
