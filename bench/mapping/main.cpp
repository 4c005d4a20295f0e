// bench_mapping [OUT.json [RAD_PER_M M_PER_M]]: a ~320 m loop (drift A east, drift B leaving it
// north and coming back around into it, VLP-16 on a vehicle at 5 m/s, raw frames and IMU), mapped
// with adit::slam::Mapper with IMU (deskew on) and without deskewing (large drift), each without
// and with FPFH place recognition (MappingConfig::place_recognition). Prints and
// writes ATE, final error and loop error before/after loop closure and wall time against
// acquisition time. RAD_PER_M and M_PER_M override the odometry edges' sigma growth
// (MappingConfig::odometry_yaw_sigma_rad_per_m, odometry_sigma_per_m; lidar-inertial only).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "adit/slam/mapping.hpp"
#include "adit/slam/metrics.hpp"
#include "slam_fixtures.hpp"

using namespace adit;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  // Drift A 140 m, B's legs 50 m, 15 m bends, 70 m side (tests/slam/slam_fixtures.hpp).
  const slam::testing::LoopRoute route = slam::testing::loop_route(140, 50, 15, 70);
  const auto t_sim = Clock::now();
  const auto run =
      slam::testing::simulate_run(route.layout, route.path, 5, {.mesh_resolution_m = 0.25});
  const sim::SimTrajectory& traj = run->trajectory;
  const std::vector<double>& times = run->times;
  const std::vector<PointCloud>& frames = run->frames;
  const std::vector<ImuSample>& imu = run->imu;
  const Trajectory& truth = run->truth;
  const double sim_s = std::chrono::duration<double>(Clock::now() - t_sim).count();
  nlohmann::ordered_json out;
  out["route_m"] = traj.length();
  out["frames"] = frames.size();
  out["acquisition_s"] = times.back() - times.front();
  out["simulation_s"] = sim_s;
  const bool sweep = argc > 3;
  for (int variant = 0; variant < (sweep ? 1 : 4); ++variant) {
    slam::MappingConfig config;
    config.odometry.deskew = variant % 2 == 0;
    config.place_recognition = variant >= 2;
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
    std::size_t accepted = 0, places = 0;
    for (const auto& l : r.loops) {
      accepted += l.accepted ? 1 : 0;
      places += l.accepted && l.candidate.source == slam::LoopSource::place_recognition ? 1 : 0;
    }
    const char* names[] = {"lidar_inertial", "no_deskew", "lidar_inertial_places",
                           "no_deskew_places"};
    const char* name = names[variant];
    out[name] = {{"keyframes", r.keyframes.size()},
                 {"loops_accepted", accepted},
                 {"loops_rejected", r.loops.size() - accepted},
                 {"place_loops_accepted", places},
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
        "%s: %.0f m, %zu frames, %zu keyframes, loops %zu/%zu (%zu by place recognition), ATE %.3f "
        "-> %.3f m, "
        "final %.3f -> %.3f m, loop error %.3f -> %.3f m, wall %.1f s for %.1f s "
        "(%.0f%%)\n",
        name, traj.length(), frames.size(), r.keyframes.size(), accepted, r.loops.size(), places,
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
