#pragma once
// `adit scan FRAMES_DIR -o OUT_DIR [--imu FILE]`: the SLAM front end on raw LiDAR frames;
// `adit localize --frames DIR` runs the same before uploading.

#include <CLI/CLI.hpp>
#include <string>

#include "adit/slam/scan.hpp"

namespace adit::client {

struct ScanArgs {
  std::string frames, out, imu, format = "las";
  double max_range = 60.0;
  bool no_deskew = false;
};

/// Runs the front end on `a.frames` with progress on stderr and writes
/// `a.out`/{trajectory.tum, cloud.<format>, report.json}. Throws on unreadable input.
slam::ScanResult scan_frames(const ScanArgs& a);

/// Adds the `scan` subcommand. It runs from its own callback; on failure it reports the
/// problem on stderr and ends the parse with a non-zero exit code (CLI::RuntimeError).
void add_scan_command(CLI::App& app);

}  // namespace adit::client
