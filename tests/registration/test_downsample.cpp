#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

#include "adit/registration/downsample.hpp"

using adit::registration::CellMode;
using adit::registration::downsample;
using adit::registration::DownsampleConfig;
using adit::registration::Points;

namespace {

Points random_box(std::mt19937& rng, int n, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Points points(n);
  for (auto& p : points) {
    for (int d = 0; d < 3; ++d) p[d] = lo[d] + (hi[d] - lo[d]) * u(rng);
  }
  return points;
}

DownsampleConfig no_isolated(DownsampleConfig config) {
  config.isolated.enabled = false;
  return config;
}

}  // namespace

TEST(Downsample, OctreeCellSizeAndNearestToCentreMatchBruteForce) {
  std::mt19937 rng(7);
  const Points points = random_box(rng, 5000, {-3.f, 1.f, 0.f}, {5.f, 4.f, 2.f});
  DownsampleConfig config;
  config.mode = CellMode::octree;
  config.octree_level = 4;
  config = no_isolated(config);
  const auto result = downsample(points, config);

  // Bounding cube: largest extent 8 m (x), expanded by 1%; 16 cells per axis.
  Eigen::Vector3d lo = points[0].cast<double>(), hi = lo;
  for (const auto& p : points)
    lo = lo.cwiseMin(p.cast<double>()), hi = hi.cwiseMax(p.cast<double>());
  const double extent = (hi - lo).maxCoeff();
  const double edge = extent * 1.01 / 16.0;
  EXPECT_NEAR(result.cell_size, edge, 1e-12);
  const Eigen::Vector3d origin = 0.5 * (lo + hi) - Eigen::Vector3d::Constant(0.5 * extent);

  // Brute force: for every occupied cell, the point nearest its centre.
  std::map<std::tuple<int, int, int>, int> best;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const Eigen::Vector3d rel = (points[i].cast<double>() - origin) / edge;
    const auto cell = std::make_tuple(int(std::floor(rel.x())), int(std::floor(rel.y())),
                                      int(std::floor(rel.z())));
    const Eigen::Vector3d centre(std::get<0>(cell) + 0.5, std::get<1>(cell) + 0.5,
                                 std::get<2>(cell) + 0.5);
    auto it = best.find(cell);
    if (it == best.end()) {
      best[cell] = i;
    } else {
      const Eigen::Vector3d old = (points[it->second].cast<double>() - origin) / edge;
      if ((rel - centre).squaredNorm() < (old - centre).squaredNorm()) it->second = i;
    }
  }
  ASSERT_EQ(result.indices.size(), best.size());
  // std::map iterates lexicographically in (x, y, z): the documented output order.
  std::size_t k = 0;
  for (const auto& [cell, index] : best) {
    EXPECT_EQ(result.indices[k], index);
    EXPECT_EQ(result.points[k], points[index]);
    ++k;
  }
  EXPECT_NEAR((result.grid_origin - origin).norm(), 0.0, 1e-9);
  // The reported grid puts every kept point in its own cell of the stated edge.
  std::set<std::tuple<int, int, int>> cells;
  for (const auto& p : result.points) {
    const Eigen::Vector3d rel = (p.cast<double>() - result.grid_origin) / result.cell_size;
    cells.insert({int(std::floor(rel.x())), int(std::floor(rel.y())), int(std::floor(rel.z()))});
    EXPECT_TRUE((rel.array() >= 0.0).all() && (rel.array() < 16.0).all());
  }
  EXPECT_EQ(cells.size(), result.points.size());
}

TEST(Downsample, OctreeLevelHalvesCellEdge) {
  std::mt19937 rng(3);
  const Points points = random_box(rng, 2000, {0.f, 0.f, 0.f}, {10.f, 2.f, 2.f});
  DownsampleConfig config = no_isolated({});
  config.mode = CellMode::octree;
  config.octree_level = 3;
  const auto coarse = downsample(points, config);
  config.octree_level = 4;
  const auto fine = downsample(points, config);
  EXPECT_NEAR(coarse.cell_size, 2.0 * fine.cell_size, 1e-12);
  EXPECT_GT(fine.points.size(), coarse.points.size());
}

TEST(Downsample, VoxelModeIsDeterministicUnderPermutation) {
  std::mt19937 rng(11);
  const Points points = random_box(rng, 20000, {-10.f, -2.f, -1.f}, {10.f, 2.f, 3.f});
  const DownsampleConfig config = no_isolated({});
  const auto a = downsample(points, config);

  std::vector<int> perm(points.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  Points shuffled(points.size());
  for (std::size_t i = 0; i < perm.size(); ++i) shuffled[i] = points[perm[i]];
  const auto b = downsample(shuffled, config);

  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i], b.points[i]);
    EXPECT_EQ(a.indices[i], perm[b.indices[i]]);
  }
  // Voxel grid anchored at the frame origin with the stated edge.
  EXPECT_DOUBLE_EQ(a.cell_size, 0.5);
  EXPECT_NEAR(a.grid_origin.x(), -10.0, 1e-9);
  // One point per 0.5 m voxel: at most ceil(20/0.5)*ceil(4/0.5)*ceil(4/0.5) cells.
  EXPECT_LE(a.points.size(), 40u * 8u * 8u);
  EXPECT_GT(a.points.size(), 40u * 8u * 8u * 9u / 10u);  // 20000 points fill almost all
}

TEST(Downsample, IsolatedMistIsRemovedAndWallKept) {
  std::mt19937 rng(5);
  // Dense wall: plane x = 0, 10 m x 4 m sampled at ~5 cm with 1 cm noise.
  std::normal_distribution<float> noise(0.f, 0.01f);
  Points points;
  for (float y = 0.f; y < 10.f; y += 0.05f) {
    for (float z = 0.f; z < 4.f; z += 0.05f) points.push_back({noise(rng), y, z});
  }
  const int wall = static_cast<int>(points.size());
  // Sparse mist in front of it: 300 points in 10 x 4 x 4 m (~1.9 per m^3).
  const Points mist = random_box(rng, 300, {0.6f, 0.f, 0.f}, {4.6f, 10.f, 4.f});
  points.insert(points.end(), mist.begin(), mist.end());

  DownsampleConfig config;  // isolated-point removal on by default
  const auto result = downsample(points, config);
  int kept_wall = 0, kept_mist = 0;
  for (int i : result.indices) (i < wall ? kept_wall : kept_mist)++;
  EXPECT_LE(kept_mist, 3);  // of 300
  EXPECT_GE(result.num_isolated, 290);
  // The wall's voxels all survive: 20 x 8 voxels of 0.5 m (the wall straddles x = 0).
  EXPECT_GE(kept_wall, 160);

  const auto raw = downsample(points, no_isolated(config));
  int raw_mist = 0;
  for (int i : raw.indices) raw_mist += i >= wall;
  EXPECT_GE(raw_mist, 250);  // without removal most mist points become their own voxel
}

TEST(Downsample, IsolatedCountMatchesBruteForce) {
  std::mt19937 rng(9);
  // Clusters of varied density so that counts straddle the threshold.
  Points points;
  for (int c = 0; c < 30; ++c) {
    const Points centre = random_box(rng, 1, {-5.f, -5.f, -5.f}, {5.f, 5.f, 5.f});
    const float spread = 0.2f + 0.1f * static_cast<float>(c % 10);
    const Points blob = random_box(rng, 40, centre[0] - Eigen::Vector3f::Constant(spread),
                                   centre[0] + Eigen::Vector3f::Constant(spread));
    points.insert(points.end(), blob.begin(), blob.end());
  }
  for (const int k : {0, 1, 4, 10}) {
    adit::registration::IsolatedPointConfig config;
    config.min_neighbors = k;
    const auto kept = adit::registration::non_isolated_indices(points, config);
    std::vector<int> expected;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      int count = 0;
      for (int j = 0; j < static_cast<int>(points.size()); ++j) {
        count += j != i && (points[j] - points[i]).squaredNorm() < 0.25f;
      }
      if (count >= k) expected.push_back(i);
    }
    EXPECT_EQ(kept, expected) << "min_neighbors " << k;
    if (k == 4) {
      EXPECT_GT(kept.size(), points.size() / 10);  // the threshold really splits the set
      EXPECT_LT(kept.size(), points.size() * 9 / 10);
    }
  }
}

TEST(Downsample, RejectsBadInput) {
  Points points = {{0.f, 0.f, 0.f}, {std::nanf(""), 0.f, 0.f}};
  EXPECT_THROW(downsample(points), std::invalid_argument);
  points[1] = {1.f, 1.f, 1.f};
  DownsampleConfig config;
  config.voxel_size = 0.f;
  EXPECT_THROW(downsample(points, config), std::invalid_argument);
  config = {};
  config.mode = CellMode::octree;
  config.octree_level = 25;
  EXPECT_THROW(downsample(points, config), std::invalid_argument);
  config.octree_level = 2;
  config.isolated.enabled = false;
  EXPECT_EQ(downsample(points, config).points.size(), 2u);
  EXPECT_TRUE(downsample(Points{}).points.empty());
}
