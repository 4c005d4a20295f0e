#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adit/slam/floor_plane.hpp"
#include "adit/slam/pose_graph.hpp"

namespace adit::slam {
namespace {

using registration::Matrix6d;

Eigen::Isometry3d pose(const Eigen::Vector3d& p, double yaw, double pitch = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

Matrix6d info(double sigma_t, double sigma_r) {
  Matrix6d m = Matrix6d::Zero();
  m.diagonal() << Eigen::Vector3d::Constant(1 / (sigma_t * sigma_t)),
      Eigen::Vector3d::Constant(1 / (sigma_r * sigma_r));
  return m;
}

// Odometry edges from the truth with a bias per step (yaw, pitch, z) and seeded noise;
// `initial` gets the chained odometry.
std::vector<PoseGraphEdge> drifting_odometry(const std::vector<Eigen::Isometry3d>& truth,
                                             double yaw_bias, double pitch_bias,
                                             std::vector<Eigen::Isometry3d>& initial) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 0.002);
  std::vector<PoseGraphEdge> edges;
  initial = {truth[0]};
  for (std::size_t i = 1; i < truth.size(); ++i) {
    Eigen::Isometry3d d = truth[i - 1].inverse() * truth[i];
    d.linear() = d.linear() * (Eigen::AngleAxisd(yaw_bias + noise(rng), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch_bias, Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    d.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    edges.push_back({i - 1, i, d, info(0.02, 0.005), false});
    initial.push_back(initial.back() * d);
  }
  return edges;
}

double max_error(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, (a[i].translation() - b[i].translation()).norm());
  return m;
}

// 1.1 laps of a 15 m radius circle, a node every ~1.2 m; the last 8 nodes revisit the first 8.
std::vector<Eigen::Isometry3d> circle_truth() {
  std::vector<Eigen::Isometry3d> truth;
  for (int i = 0; i < 88; ++i) {
    const double a = 2 * M_PI * i / 80.0;
    truth.push_back(pose({15 * std::sin(a), 15 - 15 * std::cos(a), 0}, a));
  }
  return truth;
}

std::vector<PoseGraphEdge> loops(const std::vector<Eigen::Isometry3d>& truth) {
  std::vector<PoseGraphEdge> e;
  for (std::size_t i = 0; i < 8; ++i)
    e.push_back({i, i + 80, truth[i].inverse() * truth[i + 80], info(0.02, 0.002), true});
  return e;
}

TEST(PoseGraph, LoopClosureRemovesInjectedDrift) {
  const auto truth = circle_truth();
  std::vector<Eigen::Isometry3d> initial;
  auto edges = drifting_odometry(truth, 0.004, 0.0, initial);
  const double before = max_error(initial, truth);
  EXPECT_GT(before, 3.0);  // the injected drift is real
  const PoseGraphResult odo_only = optimize_pose_graph(initial, edges, {}, {}, {});
  EXPECT_NEAR(max_error(odo_only.T_world_node, initial), 0.0, 1e-6);  // nothing to correct
  for (const auto& l : loops(truth)) edges.push_back(l);
  const PoseGraphResult r = optimize_pose_graph(initial, edges, {}, {}, {});
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.final_cost, 0.05 * r.initial_cost);
  EXPECT_LT(max_error(r.T_world_node, truth), 0.25);
  // The loop residuals are small after optimization.
  for (std::size_t k = 0; k < 8; ++k) {
    const auto& l = edges[edges.size() - 8 + k];
    EXPECT_LT(edge_error(r.T_world_node[l.from], r.T_world_node[l.to], l).head<3>().norm(), 0.05);
  }
}

TEST(PoseGraph, RobustLossIgnoresAWrongLoop) {
  const auto truth = circle_truth();
  std::vector<Eigen::Isometry3d> initial;
  auto edges = drifting_odometry(truth, 0.004, 0.0, initial);
  for (const auto& l : loops(truth)) edges.push_back(l);
  const PoseGraphResult good = optimize_pose_graph(initial, edges, {}, {}, {});
  // A false loop between opposite sides of the circle, 30 m apart, claimed to be 0.5 m.
  PoseGraphEdge wrong{20, 60, Eigen::Isometry3d::Identity(), info(0.02, 0.002), true};
  wrong.T_from_to.translation() = Eigen::Vector3d(0.5, 0, 0);
  edges.push_back(wrong);
  const PoseGraphResult r = optimize_pose_graph(initial, edges, {}, {}, {});
  EXPECT_LT(max_error(r.T_world_node, good.T_world_node), 0.3);
  EXPECT_LT(max_error(r.T_world_node, truth), 0.5);
}

// Level 1 (z 0), a 7 deg ramp down, level 2 (z about -5), a node every 1.5 m, with a pitch
// bias that makes the odometry sink; floor planes from the truth's floor under each node.
struct TwoLevels {
  std::vector<Eigen::Isometry3d> truth;
  std::vector<Eigen::Vector4d> floor_world;
};
TwoLevels two_levels() {
  TwoLevels t;
  const double g = 7 * M_PI / 180, step = 1.5;
  Eigen::Vector3d p(0, 0, 0);
  for (int i = 0; i < 66; ++i) {
    const double pitch = (i >= 20 && i < 46) ? g : 0.0;  // sensor pitches with the ramp (nose down)
    t.truth.push_back(pose(p + Eigen::Vector3d(0, 0, 2.4), 0, pitch));
    const Eigen::Vector3d n = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                              Eigen::Vector3d::UnitZ();  // the floor's up normal
    t.floor_world.emplace_back(n.x(), n.y(), n.z(), -n.dot(p));
    p += step * Eigen::Vector3d(std::cos(pitch), 0, -std::sin(pitch));
  }
  return t;
}

TEST(PoseGraph, FloorPlanesKeepLevelsAndRampApart) {
  const TwoLevels tl = two_levels();
  std::vector<Eigen::Isometry3d> initial;
  const auto edges = drifting_odometry(tl.truth, 0.0, -0.003, initial);
  std::vector<std::optional<Eigen::Vector4d>> local;
  for (std::size_t i = 0; i < tl.truth.size(); ++i)
    local.push_back(transform_plane(tl.truth[i].inverse(), tl.floor_world[i]));
  const auto floors = floor_constraints(tl.truth, local, 10);
  // No constraint crosses the top (nodes 19-20) or the foot (45-46) of the ramp.
  for (const auto& f : floors) {
    EXPECT_FALSE(f.a < 20 && f.b >= 20) << f.a << "-" << f.b;
    EXPECT_FALSE(f.a < 46 && f.b >= 46) << f.a << "-" << f.b;
  }
  EXPECT_GT(floors.size(), 5 * tl.truth.size());
  double before = 0;
  for (std::size_t i = 0; i < tl.truth.size(); ++i)
    before =
        std::max(before, std::abs(initial[i].translation().z() - tl.truth[i].translation().z()));
  EXPECT_GT(before, 1.0);
  // Floors alone: level 1 (tied to the fixed node 0) stays put; the ramp's grade, and so
  // level 2's depth, rest on the odometry at the two grade changes. With gravity priors
  // (the IMU) every node comes back.
  std::vector<GravityPrior> gravity;
  for (std::size_t i = 0; i < tl.truth.size(); ++i)
    gravity.push_back({i, tl.truth[i].rotation().transpose() * Eigen::Vector3d::UnitZ(),
                       Eigen::Vector3d::UnitZ()});
  double spread[2] = {0, 0};  // of level 2's heights, without and with gravity
  for (int with_gravity = 0; with_gravity < 2; ++with_gravity) {
    const PoseGraphResult r = optimize_pose_graph(
        initial, edges, floors, with_gravity ? gravity : std::vector<GravityPrior>{}, {});
    EXPECT_TRUE(r.converged) << r.message;
    for (std::size_t i = 0; i < tl.truth.size(); ++i) {
      // With gravity the world's up is estimated too, so level 2 may still sit a little off.
      const double tol = i < 20 ? 0.05 : (with_gravity ? 0.25 : 0.6);
      EXPECT_NEAR(r.T_world_node[i].translation().z(), tl.truth[i].translation().z(), tol)
          << "node " << i << " gravity " << with_gravity;
    }
    // Level 2 (4.75 m under level 1) is not pulled onto level 1; with gravity it is flat.
    double zmin = 1e9, zmax = -1e9;
    for (std::size_t i = 46; i < tl.truth.size(); ++i) {
      zmin = std::min(zmin, r.T_world_node[i].translation().z());
      zmax = std::max(zmax, r.T_world_node[i].translation().z());
    }
    EXPECT_LT(zmax, tl.truth.front().translation().z() - 4.0);
    spread[with_gravity] = zmax - zmin;
  }
  // Gravity levels level 2 (its tilt comes from the biased odometry at the ramp's foot).
  EXPECT_LT(spread[1], 0.15);
  EXPECT_LT(spread[1], 0.5 * spread[0]);
  EXPECT_LT(tl.truth.back().translation().z(), tl.truth.front().translation().z() - 4.5);
}

TEST(PoseGraph, GravityAndAnchorsCorrectTiltAndPosition) {
  const auto truth = circle_truth();
  std::vector<Eigen::Isometry3d> initial;
  const auto edges = drifting_odometry(truth, 0.004, 0.002, initial);
  std::vector<GravityPrior> gravity;
  std::vector<AnchorPoint> anchors;
  for (std::size_t i = 0; i < truth.size(); ++i)
    gravity.push_back(
        {i, truth[i].rotation().transpose() * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()});
  for (std::size_t i : {0, 22, 44, 66, 87}) {
    const Eigen::Vector3d p(0.5, 2.0, 0.3);
    anchors.push_back({i, p, truth[i] * p});
  }
  const PoseGraphResult r = optimize_pose_graph(initial, edges, {}, gravity, anchors);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_GT(max_error(initial, truth), 3.0);
  EXPECT_LT(max_error(r.T_world_node, truth), 0.35);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Vector3d up = r.T_world_node[i].rotation().transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_LT(std::acos(std::min(1.0, up.dot(gravity[i].up_in_node))), 0.01) << i;
  }
}

TEST(PoseGraph, RefusesBadInput) {
  std::vector<Eigen::Isometry3d> two(2, Eigen::Isometry3d::Identity());
  PoseGraphEdge e{0, 5, Eigen::Isometry3d::Identity(), info(0.1, 0.1), false};
  EXPECT_THROW(optimize_pose_graph(two, {e}, {}, {}, {}), std::invalid_argument);
  e.to = 1;
  e.information = -Matrix6d::Identity();
  EXPECT_THROW(optimize_pose_graph(two, {e}, {}, {}, {}), std::invalid_argument);
  e.information(0, 0) = NAN;
  EXPECT_THROW(optimize_pose_graph(two, {e}, {}, {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace adit::slam
