// adit-map build FRAMES_DIR -o OUT_DIR [--imu FILE] [--gcps FILE]: build a map from a
// mapping run's raw LiDAR frames: odometry, keyframes, loop closure, a pose graph with
// floor planes (and surveyed anchors), and the map cloud beside its trajectory, ready for
// `adit-map georef` and `adit-map pack`. Floor planes are opt-in (--floor-planes).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "adit/geo/control_points.hpp"
#include "adit/io/read.hpp"
#include "adit/slam/build.hpp"
#include "commands.hpp"

namespace adit::map_tools {
namespace {

struct BuildOptions {
  std::string frames;
  std::string output;
  std::string imu;
  std::string gcps;
  std::string format = "las";
  double voxel = 0.1;
  bool floor = false;
  bool no_loops = false;
  bool places = false;
  bool no_gravity = false;
  bool quiet = false;
};

std::vector<slam::SurveyedPoint> read_survey(const std::string& path) {
  if (path.empty()) return {};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::ReadError(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  std::vector<slam::SurveyedPoint> out;
  for (const auto& p : geo::parse_control_points(s.str(), path))
    if (!p.check) out.push_back({p.map, p.grid});
  if (out.size() < 3)
    throw geo::GeorefError(path + ": " + std::to_string(out.size()) +
                           " control points (not counting check points); at least 3 needed");
  return out;
}

int run_build_command(const BuildOptions& o) {
  slam::BuildConfig config;
  config.cloud_format = o.format;
  config.mapping.assembly.voxel_m = o.voxel;
  config.mapping.floor_constraints = o.floor;
  if (o.no_loops) config.mapping.loop_rounds = 0;
  config.mapping.place_recognition = o.places;
  config.mapping.gravity_priors = !o.no_gravity;
  const auto survey = read_survey(o.gcps);
  std::string last;
  std::size_t last_percent = 0;
  const slam::BuildProgress progress = [&](const std::string& stage, std::size_t done,
                                           std::size_t total) {
    if (o.quiet) return;
    const std::size_t percent = total > 0 ? 100 * done / total : 100;
    if (stage != last) {
      if (!last.empty()) std::cerr << '\n';
      last = stage;
    } else if (percent == last_percent && done != total) {
      return;  // one line update per percent
    }
    last_percent = percent;
    std::fprintf(stderr, "\r  %-14s %6zu / %-6zu", stage.c_str(), done, total);
  };
  const slam::BuildResult r = slam::run_build(o.frames, o.imu, survey, config, progress);
  if (!o.quiet) std::cerr << '\n';
  slam::write_build(o.output, r, config);
  std::size_t accepted = 0;
  for (const auto& l : r.mapping.loops) accepted += l.accepted ? 1 : 0;
  std::printf(
      "%s: %zu frames, %.0f m, %zu keyframes, loops %zu accepted / %zu rejected (loop error "
      "%.3f -> %.3f m), %zu floor constraints, %zu anchors, map %zu points\n"
      "  wall %.1f s for %.1f s of acquisition (%.0f%%)\n",
      o.output.c_str(), r.mapping.frames.size(), slam::path_length(r.mapping.frames),
      r.mapping.keyframes.size(), accepted, r.mapping.loops.size() - accepted,
      r.mapping.loop_error_before_m, r.mapping.loop_error_after_m, r.mapping.floor_constraints,
      r.mapping.anchors, r.map.size(), r.wall_seconds, r.acquisition_seconds,
      r.acquisition_seconds > 0 ? 100.0 * r.wall_seconds / r.acquisition_seconds : 0.0);
  return ok;
}

}  // namespace

void add_build_command(CLI::App& app) {
  auto o = std::make_shared<BuildOptions>();
  auto* cmd = app.add_subcommand(
      "build",
      "Build a map from a mapping run's raw LiDAR frames (a folder of PCD/PLY/LAS/XYZ/KITTI .bin "
      "with times.txt, timestamps.csv or numeric file names): odometry, keyframes, loop "
      "closure, a pose graph (IMU gravity priors; optional floor planes, surveyed anchors), the "
      "map cloud (map.las), its trajectory "
      "(trajectory.tum) and report.json in OUT_DIR, in the mapping frame (the first frame's "
      "sensor frame) for `adit-map georef` and `adit-map pack`.");
  cmd->add_option("frames", o->frames, "folder of raw frames")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--output", o->output, "output folder (created)")->required();
  cmd->add_option("--imu", o->imu, "IMU CSV t,gx,gy,gz,ax,ay,az (s, rad/s, m/s^2)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--gcps", o->gcps,
                  "control points id,x,y,z,E,N,H[,check] (x,y,z in this run's mapping frame) "
                  "anchoring the pose graph")
      ->check(CLI::ExistingFile);
  cmd->add_option("--format", o->format, "map cloud format: las, ply or pcd")
      ->check(CLI::IsMember({"las", "ply", "pcd"}))
      ->capture_default_str();
  cmd->add_option("--voxel", o->voxel, "map spacing, m")
      ->check(CLI::Range(0.02, 5.0))
      ->capture_default_str();
  cmd->add_flag("--floor-planes", o->floor,
                "floor-plane constraints between keyframes on one local plane (experimental)");
  cmd->add_flag("--no-loops", o->no_loops, "no loop closure");
  cmd->add_flag("--place-recognition", o->places,
                "also find loops by FPFH place recognition (loops the odometry drifted past "
                "12 m; costs ~0.2 s a keyframe)");
  cmd->add_flag("--no-gravity", o->no_gravity, "no gravity (roll/pitch) priors from the IMU");
  cmd->add_flag("--quiet", o->quiet, "no progress output");
  cmd->callback([o] {
    const int rc = run_build_command(*o);
    if (rc != ok) throw CLI::RuntimeError(rc);
  });
}

}  // namespace adit::map_tools
