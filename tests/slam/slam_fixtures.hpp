#pragma once
// Simulated LiDAR runs for the front-end tests: one drift of a simulator preset, a vehicle
// VLP-16 run along part of it (raw, distorted frames with per-point time), the exact
// trajectory and a noisy IMU. Each run is made once per test binary.

#include <memory>
#include <string>
#include <vector>

#include "adit/sim/imu.hpp"
#include "adit/sim/mine_mesh.hpp"
#include "adit/sim/presets.hpp"
#include "adit/sim/raycaster.hpp"
#include "adit/sim/scan.hpp"
#include "adit/sim/sensor.hpp"
#include "adit/sim/trajectory.hpp"
#include "adit/slam/imu.hpp"

namespace adit::slam::testing {

struct SimRun {
  sim::Mine mine;
  std::unique_ptr<sim::RayCaster> caster;
  sim::Trajectory trajectory;
  std::vector<double> times;
  std::vector<PointCloud> frames;
  std::vector<ImuSample> imu;
};

/// The preset's first drift only, from arc length `from` to `to` (m).
inline std::unique_ptr<SimRun> simulate_run(const std::string& preset, double from, double to,
                                            std::uint64_t seed = 3, bool noise = true) {
  auto run = std::make_unique<SimRun>();
  sim::MineLayout layout = sim::make_layout(preset, seed);
  layout.drifts.resize(1);
  std::erase_if(layout.zones, [](const sim::Zone& z) { return z.drift != 0; });
  sim::MeshConfig mc;
  mc.resolution_m = 0.2;
  run->mine = sim::build_mine(layout, mc, seed);
  run->caster = std::make_unique<sim::RayCaster>(run->mine.mesh);
  const auto& c = layout.drifts[0].centerline;
  std::vector<Eigen::Vector3d> path;
  double s = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i > 0) s += (c[i] - c[i - 1]).norm();
    if (s >= from && s <= to) path.push_back(c[i]);
  }
  run->trajectory = sim::make_trajectory({path}, sim::vehicle_motion(), 0.0, seed);
  const sim::SensorSpec& spec = sim::sensor("vlp16");
  run->times = sim::frame_times(spec, run->trajectory);
  sim::World world{&run->mine.mesh, run->caster.get(), {}, {}};
  for (std::size_t i = 0; i < run->times.size(); ++i)
    run->frames.push_back(sim::simulate_frame(world, spec, run->trajectory, run->times[i],
                                              sim::FrameEffects{noise, false, false},
                                              seed * 1000 + i));
  for (const auto& m : sim::simulate_imu(run->trajectory, sim::ImuConfig{}, true, seed).samples)
    run->imu.push_back({m.t, m.gyro, m.accel});
  return run;
}

}  // namespace adit::slam::testing
