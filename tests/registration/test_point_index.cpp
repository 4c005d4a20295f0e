// PointIndex against brute force: nearest within a radius, k nearest, and radius search
// with and without a cap, on random points and on a lattice where many distances tie.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "adit/registration/point_index.hpp"

namespace adit::registration {
namespace {

// Every point within squared distance `r2` (strictly), by distance then index.
std::vector<Neighbor> brute(const Points& pts, const Eigen::Vector3f& q, float r2) {
  std::vector<Neighbor> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float d = (pts[i] - q).squaredNorm();
    if (d < r2) out.push_back({static_cast<int>(i), d});
  }
  std::sort(out.begin(), out.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.index < b.index);
  });
  return out;
}

Points random_points(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  Points pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

// Distances only: equally near points may come back in another order than brute force's
// index order when they tie, but the distances must be the k smallest.
void expect_same_distances(const std::vector<Neighbor>& got, const std::vector<Neighbor>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_FLOAT_EQ(got[i].squared_distance, want[i].squared_distance) << "rank " << i;
    if (i > 0) {
      EXPECT_LE(got[i - 1].squared_distance, got[i].squared_distance);
    }
  }
}

TEST(PointIndex, NearestWithinARadiusMatchesBruteForce) {
  const Points pts = random_points(3000, 1);
  const PointIndex index(pts);
  const Points queries = random_points(300, 2);
  int found = 0;
  for (const auto& q : queries) {
    const auto want = brute(pts, q, 0.3f * 0.3f);
    const Neighbor got = index.nearest(q, 0.3f);
    ASSERT_EQ(got.found(), !want.empty());
    if (!got.found()) continue;
    ++found;
    EXPECT_EQ(got.index, want.front().index);
    EXPECT_FLOAT_EQ(got.squared_distance, want.front().squared_distance);
  }
  // The radius is one both ways: some queries find a point and some do not.
  EXPECT_GT(found, 30);
  EXPECT_LT(found, 270);
  // Without a radius there is always one.
  EXPECT_EQ(index.nearest(Eigen::Vector3f(100, 0, 0)).index,
            brute(pts, Eigen::Vector3f(100, 0, 0), 1e9f).front().index);
}

TEST(PointIndex, KNearestAndRadiusSearchMatchBruteForce) {
  const Points pts = random_points(2000, 3);
  const PointIndex index(pts);
  std::vector<Neighbor> got;
  for (const auto& q : random_points(100, 4)) {
    const auto all = brute(pts, q, 1e9f);
    index.knn(q, 7, got);
    expect_same_distances(got, {all.begin(), all.begin() + 7});

    const auto within = brute(pts, q, 1.2f * 1.2f);
    index.radius(q, 1.2f, got);
    expect_same_distances(got, within);
    index.radius(q, 1.2f, got, 5);  // the 5 nearest of those
    expect_same_distances(
        got, {within.begin(), within.begin() + std::min<std::size_t>(5, within.size())});
  }
}

TEST(PointIndex, TiesAndEdgeCases) {
  // A unit lattice: from a lattice point, six neighbours tie at distance 1.
  Points pts;
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 5; ++y)
      for (int z = 0; z < 5; ++z) pts.emplace_back(x, y, z);
  const PointIndex index(pts);
  std::vector<Neighbor> got{{1, 1.f}};  // stale content is replaced
  index.radius(Eigen::Vector3f(2, 2, 2), 1.01f, got);
  ASSERT_EQ(got.size(), 7u);
  EXPECT_EQ(got.front().squared_distance, 0.f);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_FLOAT_EQ(got[i].squared_distance, 1.f);
  // Distance equal to the radius is outside, as FLANN's radius sets keep it.
  index.radius(Eigen::Vector3f(2, 2, 2), 1.0f, got);
  EXPECT_EQ(got.size(), 1u);
  index.radius(Eigen::Vector3f(2, 2, 2), 1.01f, got, 3);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_FLOAT_EQ(got[2].squared_distance, 1.f);
  // k beyond the point count returns every point; k <= 0 and radius <= 0 return none.
  index.knn(Eigen::Vector3f(0, 0, 0), 1000, got);
  EXPECT_EQ(got.size(), pts.size());
  index.knn(Eigen::Vector3f(0, 0, 0), 0, got);
  EXPECT_TRUE(got.empty());
  index.radius(Eigen::Vector3f(0, 0, 0), 0.f, got);
  EXPECT_TRUE(got.empty());
  EXPECT_FALSE(index.nearest(Eigen::Vector3f(50, 50, 50), 1.f).found());
}

TEST(PointIndex, RefusesBadInput) {
  EXPECT_THROW(PointIndex(Points{}), std::invalid_argument);
  EXPECT_THROW(PointIndex(Points{{0, 0, std::numeric_limits<float>::quiet_NaN()}}),
               std::invalid_argument);
  PointIndexConfig c;
  c.leaf_max_size = 0;
  EXPECT_THROW(PointIndex(Points{{0, 0, 0}}, c), std::invalid_argument);
}

}  // namespace
}  // namespace adit::registration
