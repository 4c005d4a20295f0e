#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "adit/sim/layout.hpp"
#include "adit/slam/mapping.hpp"
#include "adit/slam/metrics.hpp"
#include "slam_fixtures.hpp"

namespace adit::slam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The loop (drift A 60 m, B's legs 20 m, 8 m bends, 20 m side), about 130 m of route.
const testing::SimRun& loop_run() {
  static const auto run = [] {
    const testing::LoopRoute r = testing::loop_route(60, 20, 8, 20);
    return testing::simulate_run(r.layout, r.path, 5, {.mesh_resolution_m = 0.25});
  }();
  return *run;
}

MappingResult map_run(const testing::SimRun& run, const MappingConfig& config, bool imu) {
  Mapper mapper(config, imu ? run.imu : std::vector<ImuSample>{});
  for (std::size_t i = 0; i < run.frames.size(); ++i) mapper.add_frame(run.frames[i], run.times[i]);
  return mapper.finish();
}

struct Outcome {
  MappingResult r;
  TrajectoryErrors before, after;
  std::size_t accepted = 0;
};

Outcome map_and_score(const testing::SimRun& run, const MappingConfig& config, bool imu,
                      const char* name) {
  Outcome o{map_run(run, config, imu), {}, {}, 0};
  o.before = trajectory_errors(o.r.odometry_trajectory, run.truth, {});
  o.after = trajectory_errors(o.r.trajectory, run.truth, {});
  for (const auto& l : o.r.loops) o.accepted += l.accepted ? 1 : 0;
  std::printf(
      "%s: loop %.0f m, %zu keyframes, %zu/%zu loops accepted, ATE %.3f -> %.3f m, "
      "loop error %.3f -> %.3f m, final error %.3f -> %.3f m, %zu floors, %zu floor constraints\n",
      name, o.after.length_m, o.r.keyframes.size(), o.accepted, o.r.loops.size(),
      o.before.ate_rmse_m, o.after.ate_rmse_m, o.r.loop_error_before_m, o.r.loop_error_after_m,
      o.before.final_error_m, o.after.final_error_m, o.r.floors_found, o.r.floor_constraints);
  for (const auto& l : o.r.loops)
    std::printf("  loop %zu-%zu gap %.1f m dist %.2f m: %s fitness %.2f rmse %.3f corr %.2f\n",
                l.candidate.from, l.candidate.to, l.candidate.path_gap_m, l.candidate.distance_m,
                l.accepted ? "accepted" : l.reason.c_str(), l.fitness, l.rmse_m, l.correction_m);
  return o;
}

TEST(Mapping, LoopClosureOnASimulatedLoop) {
  const testing::SimRun& run = loop_run();
  const Outcome o = map_and_score(run, {}, true, "lidar-inertial");
  EXPECT_GT(o.after.length_m, 120.0);
  EXPECT_GE(o.accepted, 2u);
  EXPECT_LE(o.after.ate_rmse_m, 0.2);
  EXPECT_LE(o.after.final_error_m, 0.1);
  EXPECT_LT(o.r.loop_error_after_m, 0.02);
  EXPECT_LE(o.r.loop_error_after_m, o.r.loop_error_before_m);
  EXPECT_GT(o.r.map.points.size(), 10000u);
  EXPECT_GT(o.r.gravity_priors, o.r.keyframes.size() / 2);
}

// Without deskewing the odometry drifts by metres around the loop; the loop closures must
// find the loop from that estimate and take most of the drift out.
TEST(Mapping, LoopClosureRemovesLargeDrift) {
  const testing::SimRun& run = loop_run();
  MappingConfig config;
  config.odometry.deskew = false;
  const Outcome o = map_and_score(run, config, true, "no deskew");
  EXPECT_GT(o.before.final_error_m, 1.5);
  EXPECT_GT(o.r.loop_error_before_m, 1.0);
  EXPECT_GE(o.accepted, 2u);
  EXPECT_LT(o.r.loop_error_after_m, 0.05);
  EXPECT_LT(o.after.ate_rmse_m, 0.3);
  EXPECT_LT(o.after.ate_rmse_m, 0.3 * o.before.ate_rmse_m);
  EXPECT_LT(o.after.final_error_m, 0.3);
}

// Level 1, a straight 7 deg ramp down ~4.9 m, level 2.
const testing::SimRun& two_level_run() {
  static const auto run = [] {
    sim::MineLayout m;
    sim::Drift a;
    a.name = "ramp";
    a.centerline = {{0, 0, 0}, {1, 0, 0}};
    sim::append_straight(a.centerline, 19);
    sim::append_straight(a.centerline, 40, -std::tan(7 * kDeg));
    sim::append_straight(a.centerline, 25);
    a.infra.pipes = a.infra.cables = true;
    m.drifts.push_back(a);
    std::vector<Eigen::Vector3d> path;
    testing::append_range(path, m.drifts[0].centerline, 3, 80);
    return testing::simulate_run(m, path, 6, {.mesh_resolution_m = 0.25});
  }();
  return *run;
}

TEST(Mapping, TwoLevelsAreNotPulledOntoOnePlane) {
  const testing::SimRun& run = two_level_run();
  MappingConfig config;
  config.floor_constraints = true;  // the floors must not pull the levels together
  const Outcome o = map_and_score(run, config, true, "two levels");
  const Eigen::Isometry3d T0_inv = interpolate(run.truth, o.r.frames.front().t).inverse();
  double level1 = 0, level2 = 0, truth1 = 0, truth2 = 0;
  int n1 = 0, n2 = 0;
  for (std::size_t k = 0; k < o.r.keyframes.size(); ++k) {
    const Eigen::Isometry3d truth = T0_inv * interpolate(run.truth, o.r.keyframes[k].t);
    const Eigen::Vector3d est = o.r.optimized_poses[k].translation();
    EXPECT_NEAR(est.z(), truth.translation().z(), 0.2) << "keyframe " << k;
    const double x = (interpolate(run.truth, o.r.keyframes[k].t)).translation().x();
    if (x < 18) level1 += est.z(), truth1 += truth.translation().z(), ++n1;
    if (x > 62) level2 += est.z(), truth2 += truth.translation().z(), ++n2;
  }
  ASSERT_GT(n1, 3);
  ASSERT_GT(n2, 3);
  EXPECT_LT(truth2 / n2 - truth1 / n1, -4.5);  // the run does go down a level
  // Level 2 keeps its depth to within 4% of the separation (odometry error on the ramp),
  // far from being pulled onto level 1.
  EXPECT_NEAR(level2 / n2 - level1 / n1, truth2 / n2 - truth1 / n1, 0.2);
  EXPECT_GT(o.r.floor_constraints, o.r.keyframes.size() / 2);
}

}  // namespace
}  // namespace adit::slam
