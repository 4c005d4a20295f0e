// bench_mapping [OUT.json [RAD_PER_M M_PER_M]]: a ~320 m loop (drift A east, drift B leaving it
// north and coming back around into it, VLP-16 on a vehicle at 5 m/s, raw frames and IMU), mapped
// with adit::slam::Mapper with IMU (deskew on) and without deskewing (large drift). Prints and
// writes ATE, final error and loop error before/after loop closure and wall time against
// acquisition time. RAD_PER_M and M_PER_M override the odometry edges' sigma growth
// (MappingConfig::odometry_yaw_sigma_rad_per_m, odometry_sigma_per_m; lidar-inertial only).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "adit/sim/imu.hpp"
#include "adit/sim/layout.hpp"
#include "adit/sim/mine_mesh.hpp"
#include "adit/sim/raycaster.hpp"
#include "adit/sim/scan.hpp"
#include "adit/sim/sensor.hpp"
#include "adit/sim/trajectory.hpp"
#include "adit/slam/mapping.hpp"
#include "adit/slam/metrics.hpp"

namespace {

using namespace adit;
constexpr double kDeg = M_PI / 180.0;
using Clock = std::chrono::steady_clock;

void append_range(std::vector<Eigen::Vector3d>& path, const std::vector<Eigen::Vector3d>& line,
                  double from, double to) {
  double s = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (i > 0) s += (line[i] - line[i - 1]).norm();
    if (s >= from && s <= to) path.push_back(line[i]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  sim::MineLayout m;
  sim::Drift a;
  a.name = "a";
  a.centerline = {{0, 0, 0}, {1, 0, 0}};
  sim::append_straight(a.centerline, 139);
  a.infra.pipes = a.infra.cables = true;
  m.drifts.push_back(a);
  sim::Drift b = sim::make_branch(m, 0, 10, 90 * kDeg, 50, "b");
  sim::append_arc(b.centerline, 15, -90 * kDeg);
  sim::append_straight(b.centerline, 70);
  sim::append_arc(b.centerline, 15, -90 * kDeg);
  sim::append_straight(b.centerline, 50);
  b.cap_end = false;
  b.parent = 0;
  b.infra.vent_duct = true;
  m.drifts.push_back(b);
  std::vector<Eigen::Vector3d> path;
  append_range(path, m.drifts[0].centerline, 3, 9.5);
  append_range(path, m.drifts[1].centerline, 0.5, 1e9);
  std::vector<Eigen::Vector3d> back(m.drifts[0].centerline.rbegin(), m.drifts[0].centerline.rend());
  append_range(path, back, 140 - 109.5, 137);  // from x = 109.5 west to x = 3
  const std::uint64_t seed = 5;
  const auto t_sim = Clock::now();
  sim::MeshConfig mc;
  mc.resolution_m = 0.25;
  const sim::Mine mine = sim::build_mine(m, mc, seed);
  const sim::RayCaster caster(mine.mesh);
  const sim::Trajectory traj = sim::make_trajectory({path}, sim::vehicle_motion(), 0.0, seed);
  const sim::SensorSpec& spec = sim::sensor("vlp16");
  const std::vector<double> times = sim::frame_times(spec, traj);
  sim::World world{&mine.mesh, &caster, {}, {}};
  std::vector<PointCloud> frames;
  for (std::size_t i = 0; i < times.size(); ++i)
    frames.push_back(sim::simulate_frame(world, spec, traj, times[i],
                                         sim::FrameEffects{true, false, false}, seed * 1000 + i));
  std::vector<slam::ImuSample> imu;
  for (const auto& s : sim::simulate_imu(traj, sim::ImuConfig{}, true, seed).samples)
    imu.push_back({s.t, s.gyro, s.accel});
  Trajectory truth;
  for (const auto& s : traj.samples()) truth.poses.push_back({s.t, s.isometry()});
  const double sim_s = std::chrono::duration<double>(Clock::now() - t_sim).count();
  nlohmann::ordered_json out;
  out["route_m"] = traj.length();
  out["frames"] = frames.size();
  out["acquisition_s"] = times.back() - times.front();
  out["simulation_s"] = sim_s;
  const bool sweep = argc > 3;
  for (int variant = 0; variant < (sweep ? 1 : 2); ++variant) {
    slam::MappingConfig config;
    config.odometry.deskew = variant == 0;
    if (sweep) {
      config.odometry_yaw_sigma_rad_per_m = std::atof(argv[2]);
      config.odometry_sigma_per_m = std::atof(argv[3]);
      out["yaw_sigma_rad_per_m"] = config.odometry_yaw_sigma_rad_per_m;
      out["sigma_m_per_m"] = config.odometry_sigma_per_m;
    }
    const auto t0 = Clock::now();
    slam::Mapper mapper(config, imu);
    for (std::size_t i = 0; i < frames.size(); ++i) mapper.add_frame(frames[i], times[i]);
    const slam::MappingResult r = mapper.finish();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto before = slam::trajectory_errors(r.odometry_trajectory, truth, {});
    const auto after = slam::trajectory_errors(r.trajectory, truth, {});
    std::size_t accepted = 0;
    for (const auto& l : r.loops) accepted += l.accepted ? 1 : 0;
    const char* name = variant == 0 ? "lidar_inertial" : "no_deskew";
    out[name] = {{"keyframes", r.keyframes.size()},
                 {"loops_accepted", accepted},
                 {"loops_rejected", r.loops.size() - accepted},
                 {"ate_before_m", before.ate_rmse_m},
                 {"ate_after_m", after.ate_rmse_m},
                 {"final_error_before_m", before.final_error_m},
                 {"final_error_after_m", after.final_error_m},
                 {"loop_error_before_m", r.loop_error_before_m},
                 {"loop_error_after_m", r.loop_error_after_m},
                 {"gravity_priors", r.gravity_priors},
                 {"wall_s", wall},
                 {"odometry_s", r.odometry_seconds},
                 {"backend_s", r.backend_seconds},
                 {"wall_over_acquisition", wall / (times.back() - times.front())}};
    std::printf(
        "%s: %.0f m, %zu frames, %zu keyframes, loops %zu/%zu, ATE %.3f -> %.3f m, "
        "final %.3f -> %.3f m, loop error %.3f -> %.3f m, wall %.1f s for %.1f s "
        "(%.0f%%)\n",
        name, traj.length(), frames.size(), r.keyframes.size(), accepted, r.loops.size(),
        before.ate_rmse_m, after.ate_rmse_m, before.final_error_m, after.final_error_m,
        r.loop_error_before_m, r.loop_error_after_m, wall, times.back() - times.front(),
        100 * wall / (times.back() - times.front()));
  }
  if (argc > 1) {
    std::ofstream f(argv[1]);
    f << out.dump(2) << '\n';
  }
  return 0;
}
