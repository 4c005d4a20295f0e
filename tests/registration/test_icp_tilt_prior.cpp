// ICP's tilt prior (IcpConfig::tilt_sigma): a gravity-aligned scan's z axis held up where
// the geometry leaves the tilt free, and no pull where the geometry fixes it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "adit/registration/icp.hpp"
#include "tunnel_fixture.hpp"

namespace adit::registration {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Noisy samples of axis-aligned rectangles: each is a point on it, its unit normal and two
// half-extents along the other axes.
struct Rect {
  Eigen::Vector3f centre, normal, u, v;
};

test::Scan sample(const std::vector<Rect>& rects, int per_rect, float noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  std::normal_distribution<float> g(0.f, noise);
  test::Scan out;
  for (const auto& r : rects)
    for (int i = 0; i < per_rect; ++i) {
      out.points.push_back(r.centre + unit(rng) * r.u + unit(rng) * r.v + g(rng) * r.normal);
      out.normals.push_back(r.normal);
    }
  return out;
}

// Two vertical walls 4 m apart along y: a plane x = c is unchanged by a rotation about x, so
// the walls leave roll free (and y, z).
std::vector<Rect> corridor_walls() {
  const Eigen::Vector3f along(0, 10, 0), up(0, 0, 1.5f);
  return {{{-2, 10, 1.5f}, {1, 0, 0}, along, up}, {{2, 10, 1.5f}, {-1, 0, 0}, along, up}};
}

std::vector<Rect> closed_box() {
  auto r = corridor_walls();
  r.push_back({{0, 10, 0}, {0, 0, 1}, {2, 0, 0}, {0, 10, 0}});        // floor
  r.push_back({{0, 10, 3}, {0, 0, -1}, {2, 0, 0}, {0, 10, 0}});       // roof
  r.push_back({{0, 20, 1.5f}, {0, -1, 0}, {2, 0, 0}, {0, 0, 1.5f}});  // the face
  return r;
}

double tilt_deg(const Eigen::Isometry3d& T) {
  return std::acos(std::clamp(T.linear()(2, 2), -1.0, 1.0)) / kDeg;
}

// The source's true pose is level (a yaw and a shift); it is sampled independently of the
// target and starts rolled by 2 deg.
struct Case {
  test::Scan target;
  Points source;
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity(), start = Eigen::Isometry3d::Identity();
};

Case make_case(const std::vector<Rect>& rects) {
  Case c;
  c.target = sample(rects, 3000, 0.01f, 1);
  c.T_true.linear() = Eigen::AngleAxisd(25 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.T_true.translation() = Eigen::Vector3d(0.4, -0.3, 0.1);
  c.source = test::transform(sample(rects, 3000, 0.01f, 2), c.T_true.inverse()).points;
  c.start = Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitX()) * c.T_true;
  c.start.translation() += Eigen::Vector3d(0.05, 0, 0);
  return c;
}

TEST(IcpTiltPrior, HoldsTheUpAxisWhereTheWallsLeaveRollFree) {
  const Case c = make_case(corridor_walls());
  const PointIndex target(c.target.points);
  IcpConfig free;
  free.max_iterations = 50;
  IcpConfig held = free;
  held.tilt_sigma = 0.2 * kDeg;
  const IcpResult a = align_icp(c.source, target, c.target.normals, c.start, free);
  const IcpResult b = align_icp(c.source, target, c.target.normals, c.start, held);
  std::printf("tilt after ICP: free %.3f deg, held %.3f deg (start %.3f)\n",
              tilt_deg(a.T_target_source), tilt_deg(b.T_target_source), tilt_deg(c.start));
  EXPECT_GT(tilt_deg(a.T_target_source), 1.5);  // nothing in the walls undoes the roll
  EXPECT_LT(tilt_deg(b.T_target_source), 0.05);
  // What the walls fix, the prior leaves alone: the yaw and the across-corridor offset.
  const Eigen::Isometry3d d = c.T_true.inverse() * b.T_target_source;
  EXPECT_NEAR(std::atan2(d.linear()(1, 0), d.linear()(0, 0)) / kDeg, 0.0, 0.05);
  EXPECT_NEAR(b.T_target_source.translation().x(), c.T_true.translation().x(), 0.005);
  // The information now holds roll: its variance is about the prior's.
  const Matrix6d cov_b = b.information.matrix.inverse() * b.inlier_rmse * b.inlier_rmse;
  EXPECT_NEAR(std::sqrt(cov_b(3, 3)) / kDeg, 0.2, 0.02);
}

TEST(IcpTiltPrior, DoesNotPullAFitTheGeometryFixes) {
  const Case c = make_case(closed_box());
  const PointIndex target(c.target.points);
  IcpConfig held;
  held.max_iterations = 50;
  held.tilt_sigma = 0.2 * kDeg;
  // A scan that truly tilts 1 deg: the box's floor and roof outweigh a prior that says level.
  Case tilted = c;
  const Eigen::Isometry3d roll(Eigen::AngleAxisd(1 * kDeg, Eigen::Vector3d::UnitX()));
  tilted.T_true = roll * c.T_true;
  tilted.source =
      test::transform(sample(closed_box(), 3000, 0.01f, 2), tilted.T_true.inverse()).points;
  const IcpResult r = align_icp(tilted.source, target, c.target.normals, c.T_true, held);
  const auto [dt, dr] = test::pose_error(r.T_target_source, tilted.T_true);
  std::printf("a 1 deg tilt under a 0.2 deg prior: error %.4f m %.4f deg\n", dt, dr);
  EXPECT_LT(dr, 0.1);
  EXPECT_LT(dt, 0.01);
}

TEST(IcpTiltPrior, RefusesANegativeOrNonFiniteSigma) {
  const Case c = make_case(corridor_walls());
  const PointIndex target(c.target.points);
  for (const double s :
       {-0.1, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    IcpConfig cfg;
    cfg.tilt_sigma = s;
    EXPECT_THROW(align_icp(c.source, target, c.target.normals, c.start, cfg),
                 std::invalid_argument);
  }
}

}  // namespace
}  // namespace adit::registration
