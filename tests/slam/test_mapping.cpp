#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "adit/sim/imu.hpp"
#include "adit/sim/layout.hpp"
#include "adit/sim/mine_mesh.hpp"
#include "adit/sim/raycaster.hpp"
#include "adit/sim/scan.hpp"
#include "adit/sim/sensor.hpp"
#include "adit/sim/trajectory.hpp"
#include "adit/slam/mapping.hpp"
#include "adit/slam/metrics.hpp"

namespace adit::slam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A vehicle VLP-16 run along `path` through the mine of `layout`: raw frames, IMU, truth.
struct SimulatedRun {
  std::vector<double> times;
  std::vector<PointCloud> frames;
  std::vector<ImuSample> imu;
  Trajectory truth;
};

std::unique_ptr<SimulatedRun> simulate(sim::MineLayout layout,
                                       const std::vector<Eigen::Vector3d>& path,
                                       std::uint64_t seed) {
  auto run = std::make_unique<SimulatedRun>();
  sim::MeshConfig mc;
  mc.resolution_m = 0.25;
  const sim::Mine mine = sim::build_mine(layout, mc, seed);
  const sim::RayCaster caster(mine.mesh);
  const sim::Trajectory traj = sim::make_trajectory({path}, sim::vehicle_motion(), 0.0, seed);
  const sim::SensorSpec& spec = sim::sensor("vlp16");
  run->times = sim::frame_times(spec, traj);
  sim::World world{&mine.mesh, &caster, {}, {}};
  for (std::size_t i = 0; i < run->times.size(); ++i)
    run->frames.push_back(sim::simulate_frame(
        world, spec, traj, run->times[i], sim::FrameEffects{true, false, false}, seed * 1000 + i));
  for (const auto& m : sim::simulate_imu(traj, sim::ImuConfig{}, true, seed).samples)
    run->imu.push_back({m.t, m.gyro, m.accel});
  for (const auto& s : traj.samples()) run->truth.poses.push_back({s.t, s.isometry()});
  return run;
}

void append_range(std::vector<Eigen::Vector3d>& path, const std::vector<Eigen::Vector3d>& line,
                  double from, double to) {
  double s = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (i > 0) s += (line[i] - line[i - 1]).norm();
    if (s >= from && s <= to) path.push_back(line[i]);
  }
}

// A loop: drift A runs east 60 m; drift B leaves it at 10 m to the north and comes back
// around (straights of `side` m, two 8 m radius bends) into A at 46 m. The vehicle drives
// A to B, around, and back west along A past where it started.
const SimulatedRun& loop_run() {
  static const auto run = [] {
    sim::MineLayout m;
    sim::Drift a;
    a.name = "a";
    a.centerline = {{0, 0, 0}, {1, 0, 0}};
    sim::append_straight(a.centerline, 59);
    a.infra.pipes = a.infra.cables = true;
    m.drifts.push_back(a);
    sim::Drift b = sim::make_branch(m, 0, 10, 90 * kDeg, 20, "b");
    sim::append_arc(b.centerline, 8, -90 * kDeg);
    sim::append_straight(b.centerline, 20);
    sim::append_arc(b.centerline, 8, -90 * kDeg);
    sim::append_straight(b.centerline, 20);
    b.cap_end = false;
    b.parent = 0;
    b.infra.vent_duct = true;
    m.drifts.push_back(b);
    std::vector<Eigen::Vector3d> path;
    append_range(path, m.drifts[0].centerline, 3, 9.5);
    append_range(path, m.drifts[1].centerline, 0.5, 1e9);
    std::vector<Eigen::Vector3d> back(m.drifts[0].centerline.rbegin(),
                                      m.drifts[0].centerline.rend());
    append_range(path, back, 14.5, 57);  // from x = 45.5 west to x = 3
    return simulate(m, path, 5);
  }();
  return *run;
}

MappingResult map_run(const SimulatedRun& run, const MappingConfig& config, bool imu) {
  Mapper mapper(config, imu ? run.imu : std::vector<ImuSample>{});
  for (std::size_t i = 0; i < run.frames.size(); ++i) mapper.add_frame(run.frames[i], run.times[i]);
  return mapper.finish();
}

struct Outcome {
  MappingResult r;
  TrajectoryErrors before, after;
  std::size_t accepted = 0;
};

Outcome map_and_score(const SimulatedRun& run, const MappingConfig& config, bool imu,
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
  const SimulatedRun& run = loop_run();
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
  const SimulatedRun& run = loop_run();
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
const SimulatedRun& two_level_run() {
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
    append_range(path, m.drifts[0].centerline, 3, 80);
    return simulate(m, path, 6);
  }();
  return *run;
}

TEST(Mapping, TwoLevelsAreNotPulledOntoOnePlane) {
  const SimulatedRun& run = two_level_run();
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
