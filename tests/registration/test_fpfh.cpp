#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "adit/registration/fpfh.hpp"
#include "adit/registration/normals.hpp"

namespace reg = adit::registration;
using reg::Normals;
using reg::Points;

namespace {

// A bumpy floor and a wall: z = 0.4 sin(0.9 x) cos(0.6 y) for x, y in [0, 12], plus the
// wall x = 0, sampled on a jittered 0.25 m grid with 1 cm noise.
Points bumpy_corner(std::mt19937& rng) {
  std::uniform_real_distribution<float> jitter(-0.1f, 0.1f);
  std::normal_distribution<float> noise(0.f, 0.01f);
  Points points;
  for (float x = 0.25f; x < 12.f; x += 0.25f) {
    for (float y = 0.f; y < 12.f; y += 0.25f) {
      const float px = x + jitter(rng), py = y + jitter(rng);
      points.emplace_back(px, py, 0.4f * std::sin(0.9f * px) * std::cos(0.6f * py) + noise(rng));
    }
  }
  for (float y = 0.f; y < 12.f; y += 0.25f) {
    for (float z = 0.5f; z < 4.f; z += 0.25f) {
      points.emplace_back(noise(rng), y + jitter(rng), z + jitter(rng));
    }
  }
  return points;
}

Points grid_plane(float size, float step) {
  Points points;
  for (float x = 0.f; x <= size; x += step) {
    for (float y = 0.f; y <= size; y += step) points.emplace_back(x, y, 0.f);
  }
  return points;
}

int nearest(const Points& points, const Eigen::Vector3f& q) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(points.size()); ++i) {
    if ((points[i] - q).squaredNorm() < (points[best] - q).squaredNorm()) best = i;
  }
  return best;
}

}  // namespace

TEST(Fpfh, InvariantToRigidTransform) {
  std::mt19937 rng(21);
  const Points points = bumpy_corner(rng);
  const Eigen::Vector3f view(6.f, 6.f, 3.f);
  const auto est = reg::estimate_normals(points);
  const Normals normals = reg::orient_toward_point(points, est.normals, view);
  const auto a = reg::compute_fpfh(points, normals);

  const Eigen::Isometry3f T =
      Eigen::Translation3f(31.f, -12.f, 4.f) *
      Eigen::AngleAxisf(2.1f, Eigen::Vector3f(0.3f, -0.5f, 0.8f).normalized());
  Points moved(points.size());
  Normals turned(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    moved[i] = T * points[i];
    turned[i] = (T.linear() * normals[i]).normalized();
  }
  const auto b = reg::compute_fpfh(moved, turned);

  ASSERT_EQ(a.valid, b.valid);
  EXPECT_LT(a.num_invalid, static_cast<int>(points.size() / 100));
  std::vector<float> rel;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!a.valid[i]) continue;
    EXPECT_NEAR(a.features.col(i).sum(), 300.f, 0.05f);  // three histograms of 100
    rel.push_back((a.features.col(i) - b.features.col(i)).norm() / a.features.col(i).norm());
  }
  std::sort(rel.begin(), rel.end());
  // Float rounding can move a pair across a bin edge or the radius: rare and small.
  EXPECT_LT(rel[rel.size() / 2], 1e-4f);
  EXPECT_LT(rel[rel.size() * 99 / 100], 1e-2f);
  EXPECT_LT(rel.back(), 0.05f);
}

TEST(Fpfh, PlaneDiffersFromCorner) {
  // Plane z = 0; corner: the floor plus walls x = 0 and y = 0 (normals inward).
  const Points plane = grid_plane(10.f, 0.2f);
  const Normals plane_normals(plane.size(), Eigen::Vector3f::UnitZ());
  Points corner = grid_plane(6.f, 0.2f);
  Normals corner_normals(corner.size(), Eigen::Vector3f::UnitZ());
  for (float u = 0.f; u <= 6.f; u += 0.2f) {
    for (float v = 0.2f; v <= 6.f; v += 0.2f) {
      corner.emplace_back(0.f, u, v), corner_normals.emplace_back(1.f, 0.f, 0.f);
      corner.emplace_back(u, 0.f, v), corner_normals.emplace_back(0.f, 1.f, 0.f);
    }
  }
  const auto fp = reg::compute_fpfh(plane, plane_normals);
  const auto fc = reg::compute_fpfh(corner, corner_normals);
  const int p0 = nearest(plane, {5.f, 5.f, 0.f}), p1 = nearest(plane, {4.f, 6.f, 0.f});
  const int c0 = nearest(corner, {0.6f, 0.6f, 0.f});
  ASSERT_TRUE(fp.valid[p0] && fp.valid[p1] && fc.valid[c0]);
  const Eigen::VectorXf a = fp.features.col(p0), b = fp.features.col(p1), c = fc.features.col(c0);
  EXPECT_LT((a - b).norm() / a.norm(), 0.02f);  // two inner plane points: alike
  EXPECT_GT((a - c).norm() / a.norm(), 0.3f);   // plane vs corner: clearly different
  EXPECT_GT((a - c).norm(), 10.f * (a - b).norm());
}

TEST(Fpfh, InvalidNormalsGiveZeroFlaggedDescriptorsAndTakeNoPart) {
  std::mt19937 rng(4);
  Points points = bumpy_corner(rng);
  const auto est = reg::estimate_normals(points);
  Normals normals = reg::orient_toward_point(points, est.normals, {6.f, 6.f, 3.f});
  const auto clean = reg::compute_fpfh(points, normals);

  // Add a point with a NaN normal next to point 500, and an isolated point.
  const int probe = 500;
  points.push_back(points[probe] + Eigen::Vector3f(0.05f, 0.05f, 0.f));
  normals.push_back(Eigen::Vector3f::Constant(std::nanf("")));
  points.emplace_back(100.f, 100.f, 100.f);
  normals.emplace_back(0.f, 0.f, 1.f);
  const auto dirty = reg::compute_fpfh(points, normals);
  const int n = static_cast<int>(points.size());
  EXPECT_EQ(dirty.valid[n - 2], 0);
  EXPECT_EQ(dirty.valid[n - 1], 0);
  EXPECT_EQ(dirty.num_invalid, clean.num_invalid + 2);
  EXPECT_EQ(dirty.features.col(n - 2).norm(), 0.f);
  EXPECT_EQ(dirty.features.col(n - 1).norm(), 0.f);
  // The invalid neighbour does not change the probe's descriptor.
  EXPECT_LT((dirty.features.col(probe) - clean.features.col(probe)).norm(), 1e-4f);
}

TEST(Fpfh, ThreadCountDoesNotChangeResult) {
  std::mt19937 rng(8);
  const Points points = bumpy_corner(rng);
  const auto est = reg::estimate_normals(points);
  const Normals normals = reg::orient_toward_point(points, est.normals, {6.f, 6.f, 3.f});
  reg::FpfhConfig one;
  one.num_threads = 1;
  const auto a = reg::compute_fpfh(points, normals, one);
  const auto b = reg::compute_fpfh(points, normals);  // 2 threads
  EXPECT_EQ((a.features - b.features).cwiseAbs().maxCoeff(), 0.f);
}

TEST(Fpfh, RejectsBadInput) {
  const Points points = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}};
  EXPECT_THROW(reg::compute_fpfh(points, Normals(1)), std::invalid_argument);
  reg::FpfhConfig config;
  config.radius = 0.f;
  EXPECT_THROW(reg::compute_fpfh(points, Normals(2, Eigen::Vector3f::UnitZ()), config),
               std::invalid_argument);
  const Points bad = {{std::nanf(""), 0.f, 0.f}};
  EXPECT_THROW(reg::compute_fpfh(bad, Normals(1, Eigen::Vector3f::UnitZ())), std::invalid_argument);
  EXPECT_EQ(reg::compute_fpfh(Points{}, Normals{}).features.cols(), 0);
}
