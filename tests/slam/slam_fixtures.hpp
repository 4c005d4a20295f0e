#pragma once
// Simulated LiDAR runs for the front-end tests (and bench/mapping): a vehicle VLP-16 run
// along one drift of a simulator preset or around a built loop (raw, distorted frames with
// per-point time), the exact trajectory and a noisy IMU. Each run is made once per test
// binary.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "adit/sim/imu.hpp"
#include "adit/sim/layout.hpp"
#include "adit/sim/mine_mesh.hpp"
#include "adit/sim/presets.hpp"
#include "adit/sim/raycaster.hpp"
#include "adit/sim/scan.hpp"
#include "adit/sim/sensor.hpp"
#include "adit/sim/trajectory.hpp"
#include "adit/slam/imu.hpp"
#include "adit/trajectory.hpp"

namespace adit::slam::testing {

struct SimRun {
  sim::Mine mine;
  std::unique_ptr<sim::RayCaster> caster;
  sim::SimTrajectory trajectory;
  Trajectory truth;  ///< the trajectory's samples, T_world_sensor
  std::vector<double> times;
  std::vector<PointCloud> frames;
  std::vector<ImuSample> imu;
};

/// Appends the points of `line` whose arc length lies in [from, to] (m) to `path`.
inline void append_range(std::vector<Eigen::Vector3d>& path,
                         const std::vector<Eigen::Vector3d>& line, double from, double to) {
  double s = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (i > 0) s += (line[i] - line[i - 1]).norm();
    if (s >= from && s <= to) path.push_back(line[i]);
  }
}

/// How a simulated run is made.
struct RunOptions {
  bool noise = true;               ///< range noise and dropouts
  double mesh_resolution_m = 0.2;  ///< of the mine's mesh
  sim::MotionConfig motion = sim::vehicle_motion();
  std::vector<sim::MovingObject> movers = {};  ///< people and vehicles seen by the frames
};

/// A VLP-16 run along `legs` (stopping between them) through the mine of `layout`: raw
/// frames, a noisy IMU and the exact trajectory.
inline std::unique_ptr<SimRun> simulate_legs(const sim::MineLayout& layout,
                                             const std::vector<std::vector<Eigen::Vector3d>>& legs,
                                             std::uint64_t seed, const RunOptions& o = {}) {
  auto run = std::make_unique<SimRun>();
  sim::MeshConfig mc;
  mc.resolution_m = o.mesh_resolution_m;
  run->mine = sim::build_mine(layout, mc, seed);
  run->caster = std::make_unique<sim::RayCaster>(run->mine.mesh);
  run->trajectory = sim::make_trajectory(legs, o.motion, 0.0, seed);
  for (const auto& s : run->trajectory.samples()) run->truth.poses.push_back({s.t, s.isometry()});
  const sim::SensorSpec& spec = sim::sensor("vlp16");
  run->times = sim::frame_times(spec, run->trajectory);
  sim::World world{&run->mine.mesh, run->caster.get(), {}, o.movers};
  for (std::size_t i = 0; i < run->times.size(); ++i)
    run->frames.push_back(sim::simulate_frame(world, spec, run->trajectory, run->times[i],
                                              sim::FrameEffects{o.noise, false, !o.movers.empty()},
                                              seed * 1000 + i));
  for (const auto& m : sim::simulate_imu(run->trajectory, sim::ImuConfig{}, true, seed).samples)
    run->imu.push_back({m.t, m.gyro, m.accel});
  return run;
}

/// A VLP-16 run along `path`, as simulate_legs with one leg.
inline std::unique_ptr<SimRun> simulate_run(const sim::MineLayout& layout,
                                            const std::vector<Eigen::Vector3d>& path,
                                            std::uint64_t seed, const RunOptions& o = {}) {
  return simulate_legs(layout, {path}, seed, o);
}

/// The drift of `preset` that a one-drift run follows, without the others.
inline sim::MineLayout first_drift(const std::string& preset, std::uint64_t seed) {
  sim::MineLayout layout = sim::make_layout(preset, seed);
  layout.drifts.resize(1);
  std::erase_if(layout.zones, [](const sim::Zone& z) { return z.drift != 0; });
  return layout;
}

/// The preset's first drift only, from arc length `from` to `to` (m).
inline std::unique_ptr<SimRun> simulate_run(const std::string& preset, double from, double to,
                                            std::uint64_t seed = 3, const RunOptions& o = {}) {
  const sim::MineLayout layout = first_drift(preset, seed);
  std::vector<Eigen::Vector3d> path;
  append_range(path, layout.drifts[0].centerline, from, to);
  return simulate_run(layout, path, seed, o);
}

/// A loop and the route around it. Drift A runs east `a_length` m from the origin; drift B
/// leaves it at x = 10 m to the north for `leg` m, bends east (radius `radius`), runs `side`
/// m, bends south and comes back `leg` m into A. The route drives A to B, around, and back
/// west along A to x = 3 m.
struct LoopRoute {
  sim::MineLayout layout;
  std::vector<Eigen::Vector3d> path;
};

inline LoopRoute loop_route(double a_length, double leg, double radius, double side) {
  constexpr double kDeg = M_PI / 180.0;
  LoopRoute r;
  sim::Drift a;
  a.name = "a";
  a.centerline = {{0, 0, 0}, {1, 0, 0}};
  sim::append_straight(a.centerline, a_length - 1);
  a.infra.pipes = a.infra.cables = true;
  r.layout.drifts.push_back(a);
  sim::Drift b = sim::make_branch(r.layout, 0, 10, 90 * kDeg, leg, "b");
  sim::append_arc(b.centerline, radius, -90 * kDeg);
  sim::append_straight(b.centerline, side);
  sim::append_arc(b.centerline, radius, -90 * kDeg);
  sim::append_straight(b.centerline, leg);
  b.cap_end = false;
  b.parent = 0;
  b.infra.vent_duct = true;
  r.layout.drifts.push_back(b);
  append_range(r.path, r.layout.drifts[0].centerline, 3, 9.5);
  append_range(r.path, r.layout.drifts[1].centerline, 0.5, 1e9);
  const auto& c = r.layout.drifts[0].centerline;
  const std::vector<Eigen::Vector3d> back(c.rbegin(), c.rend());
  const double rejoin_x = 10 + 2 * radius + side;  // where B comes back into A
  append_range(r.path, back, a_length - (rejoin_x - 0.5), a_length - 3);
  return r;
}

}  // namespace adit::slam::testing
