#include "cmd_scan.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "adit/slam/scan.hpp"

namespace adit::client {
namespace {

int run_scan_command(const ScanArgs& a) {
  const slam::ScanResult r = scan_frames(a);
  std::cout << "frames            " << r.frames.size() << (r.imu ? " (with IMU)" : " (no IMU)")
            << "\n"
            << "distance          " << r.distance_m << " m\n"
            << "frames per second " << r.frames_per_second << "\n"
            << "degenerate        " << r.stretches.size() << " stretch(es)\n";
  for (const auto& s : r.stretches) {
    std::cout << "  frames " << s.first_frame << "-" << s.last_frame << ", " << s.length_m
              << " m, weak:";
    for (auto ax : s.axes) std::cout << " " << registration::pose_axis_name(ax);
    std::cout << "\n";
  }
  std::cout << "wrote             " << a.out << "/{trajectory.tum, cloud." << a.format
            << ", report.json}\n";
  return 0;
}

}  // namespace

slam::ScanResult scan_frames(const ScanArgs& a) {
  slam::ScanConfig cfg;
  cfg.cloud_format = a.format;
  cfg.odometry.max_range = a.max_range;
  cfg.odometry.deskew = !a.no_deskew;
  const bool tty = ::isatty(2) != 0;
  int last = -1;
  const auto progress = [&](std::size_t done, std::size_t total) {
    const int pct = static_cast<int>(100 * done / std::max<std::size_t>(total, 1));
    if (tty) {
      std::fprintf(stderr, "\rscan: frame %zu/%zu (%d%%)", done, total, pct);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (pct / 10 != last / 10 || done == total) {
      std::fprintf(stderr, "scan: frame %zu/%zu\n", done, total);
    }
    last = pct;
  };
  slam::ScanResult r = slam::run_scan(a.frames, a.imu, cfg, progress);
  slam::write_scan(a.out, r, cfg);
  return r;
}

void add_scan_command(CLI::App& app) {
  auto args = std::make_shared<ScanArgs>();
  auto* cmd = app.add_subcommand("scan",
                                 "Run the SLAM front end on a folder of LiDAR frames: trajectory, "
                                 "local cloud and report, ready to localize");
  cmd->add_option("frames", args->frames,
                  "Folder of frames (PCD, PLY, LAS, XYZ or KITTI .bin) with times.txt, "
                  "timestamps.csv or time-named files")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--output", args->out, "Output folder")->required();
  cmd->add_option("--imu", args->imu, "IMU CSV t,gx,gy,gz,ax,ay,az (s, rad/s, m/s^2, body frame)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--cloud-format", args->format, "las, ply or pcd")
      ->check(CLI::IsMember({"las", "ply", "pcd"}))
      ->capture_default_str();
  cmd->add_option("--max-range", args->max_range, "Metres; farther returns are dropped")
      ->check(CLI::Range(1.0, 500.0))
      ->capture_default_str();
  cmd->add_flag("--no-deskew", args->no_deskew, "Ignore per-point time");
  cmd->callback([args] {
    int code = 0;
    try {
      code = run_scan_command(*args);
    } catch (const std::exception& e) {
      std::cerr << "adit scan: " << e.what() << "\n";
      code = 2;
    }
    // Ends the parse here so that main() does not go on to another command.
    throw CLI::RuntimeError(code);
  });
}

}  // namespace adit::client
