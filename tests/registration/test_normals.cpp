#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "adit/registration/normals.hpp"

namespace reg = adit::registration;
using reg::Normals;
using reg::Points;

namespace {

double angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const double c = std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

// Cylinder of radius r along x in [0, length], ~`spacing` apart, radial noise sigma.
Points cylinder(std::mt19937& rng, double r, double length, double spacing, double sigma) {
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  Points points;
  const int na = int(2 * std::numbers::pi * r / spacing);
  for (double x = 0; x <= length; x += spacing) {
    for (int k = 0; k < na; ++k) {
      const double a = 2 * std::numbers::pi * (k + jitter(rng)) / na;
      const double rr = r + noise(rng);
      points.emplace_back(float(x + spacing * jitter(rng)), float(rr * std::cos(a)),
                          float(rr * std::sin(a)));
    }
  }
  return points;
}

}  // namespace

TEST(Normals, PlaneWithinTwoDegreesAndTowardViewpoint) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  std::normal_distribution<float> noise(0.f, 0.01f);
  const Eigen::Vector3f n_true = Eigen::Vector3f(0.3f, -0.2f, 1.f).normalized();
  const Eigen::Vector3f base(1.f, 2.f, 3.f);
  const Eigen::Vector3f e1 = n_true.unitOrthogonal(), e2 = n_true.cross(e1);
  Points points;
  for (int i = 0; i < 8000; ++i)
    points.push_back(base + u(rng) * e1 + u(rng) * e2 + noise(rng) * n_true);

  const auto est = reg::estimate_normals(points);
  EXPECT_EQ(est.num_invalid, 0);
  const Eigen::Vector3f viewpoint = base - 4.f * n_true;  // below the plane
  const Normals oriented = reg::orient_toward_point(points, est.normals, viewpoint);
  double worst = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(est.valid[i]);
    EXPECT_NEAR(oriented[i].norm(), 1.f, 1e-5f);
    worst = std::max(worst, angle_deg(oriented[i], -n_true));  // faces the viewpoint
    EXPECT_LT(est.curvature[i], 0.01f);
  }
  EXPECT_LT(worst, 2.0);
}

TEST(Normals, CylinderRadialAndOrientedTowardTrajectoryOrInterior) {
  std::mt19937 rng(2);
  const Points points = cylinder(rng, 2.5, 20.0, 0.12, 0.005);
  const auto est = reg::estimate_normals(points);
  EXPECT_EQ(est.num_invalid, 0);

  // Trajectory along the axis: nearest viewpoint in space.
  reg::Viewpoints trajectory;
  for (float x = 0.f; x <= 20.f; x += 2.f) trajectory.positions.emplace_back(x, 0.f, 0.f);
  const Normals by_pose = reg::orient_toward_viewpoints(points, est.normals, trajectory);
  // Per-point viewpoint index (all recorded from pose 3, off-axis at (6, 1, 0.5)).
  reg::Viewpoints recorded = trajectory;
  recorded.positions[3] = {6.f, 1.f, 0.5f};
  recorded.point_viewpoint.assign(points.size(), 3);
  const Normals by_index = reg::orient_toward_viewpoints(points, est.normals, recorded);
  // No viewpoint: toward the interior.
  const Normals inside = reg::orient_toward_interior(points, est.normals);

  double worst_pose = 0, worst_index = 0, worst_inside = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // Within 1 m of the open ends the ball is cut off and PCA tilts the normal.
    if (points[i].x() < 1.f || points[i].x() > 19.f) continue;
    const Eigen::Vector3f inward = -Eigen::Vector3f(0.f, points[i].y(), points[i].z()).normalized();
    worst_pose = std::max(worst_pose, angle_deg(by_pose[i], inward));
    worst_index = std::max(worst_index, angle_deg(by_index[i], inward));
    worst_inside = std::max(worst_inside, angle_deg(inside[i], inward));
    // Curvature of a 2.5 m cylinder seen through a 1 m ball: small but not planar-zero.
    EXPECT_LT(est.curvature[i], 0.05f);
  }
  EXPECT_LT(worst_pose, 2.0);
  EXPECT_LT(worst_index, 2.0);
  EXPECT_LT(worst_inside, 2.0);
}

TEST(Normals, BoxDriftWithHeadingFaceOrientedInward) {
  // Rectangular drift 4.5 m wide, 4 m high, x in [0, 20] with a rock face at x = 20.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(0.f, 20.f), uy(-2.25f, 2.25f), uz(0.f, 4.f);
  std::normal_distribution<float> noise(0.f, 0.01f);
  Points points;
  Normals truth;  // inward
  for (int i = 0; i < 6000; ++i) {
    points.emplace_back(ux(rng), uy(rng), noise(rng)), truth.emplace_back(0.f, 0.f, 1.f);
    points.emplace_back(ux(rng), uy(rng), 4.f + noise(rng)), truth.emplace_back(0.f, 0.f, -1.f);
    points.emplace_back(ux(rng), -2.25f + noise(rng), uz(rng)), truth.emplace_back(0.f, 1.f, 0.f);
    points.emplace_back(ux(rng), 2.25f + noise(rng), uz(rng)), truth.emplace_back(0.f, -1.f, 0.f);
  }
  for (int i = 0; i < 1500; ++i) {
    points.emplace_back(20.f + noise(rng), uy(rng), uz(rng)), truth.emplace_back(-1.f, 0.f, 0.f);
  }
  const auto est = reg::estimate_normals(points);
  const Normals inside = reg::orient_toward_interior(points, est.normals);
  int checked = 0, wrong = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    // Skip points within 1 m of an edge, where the 1 m ball spans two planes.
    const bool near_edge =
        (std::abs(p.y()) > 1.25f && (p.z() < 1.f || p.z() > 3.f)) || p.x() > 19.f;
    const bool face = truth[i].x() != 0.f;
    if (!est.valid[i] ||
        (near_edge && !(face && std::abs(p.y()) < 1.25f && p.z() > 1.f && p.z() < 3.f)))
      continue;
    ++checked;
    if (angle_deg(inside[i], truth[i]) > 2.0) ++wrong;
  }
  EXPECT_GT(checked, 12000);  // of 25500 (edges skipped)
  EXPECT_EQ(wrong, 0);
}

TEST(Normals, TooFewNeighboursOrCollinearAreInvalid) {
  Points points;
  for (int i = 0; i < 20; ++i) points.emplace_back(0.05f * i, 0.f, 0.f);  // a line
  points.emplace_back(10.f, 10.f, 10.f);                                  // alone
  const auto est = reg::estimate_normals(points);
  EXPECT_EQ(est.num_invalid, 21);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(est.valid[i], 0);
    EXPECT_TRUE(std::isnan(est.normals[i].x()));
    EXPECT_TRUE(std::isnan(est.curvature[i]));
  }
  // NaN normals stay NaN through orientation.
  const Normals o = reg::orient_toward_point(points, est.normals, Eigen::Vector3f::Zero());
  EXPECT_TRUE(std::isnan(o[0].x()));
}

TEST(Normals, RejectsBadInput) {
  Points points = {{0.f, 0.f, 0.f}, {std::nanf(""), 0.f, 0.f}};
  EXPECT_THROW(reg::estimate_normals(points), std::invalid_argument);
  reg::NormalConfig config;
  config.radius = -1.f;
  EXPECT_THROW(reg::estimate_normals(Points{}, config), std::invalid_argument);
  const Points ok = {{0.f, 0.f, 0.f}};
  const Normals n = {{0.f, 0.f, 1.f}};
  EXPECT_THROW(reg::orient_toward_viewpoints(ok, n, reg::Viewpoints{}), std::invalid_argument);
  reg::Viewpoints bad;
  bad.positions = {{0.f, 0.f, 1.f}};
  bad.point_viewpoint = {5};
  EXPECT_THROW(reg::orient_toward_viewpoints(ok, n, bad), std::invalid_argument);
  EXPECT_THROW(reg::orient_toward_point(ok, Normals{}, Eigen::Vector3f::Zero()),
               std::invalid_argument);
}
