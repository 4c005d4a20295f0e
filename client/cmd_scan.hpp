#pragma once
// `adit scan FRAMES_DIR -o OUT_DIR [--imu FILE]`: the SLAM front end on raw LiDAR frames.

#include <CLI/CLI.hpp>

namespace adit::client {

/// Adds the `scan` subcommand. It runs from its own callback; on failure it reports the
/// problem on stderr and ends the parse with a non-zero exit code (CLI::RuntimeError).
void add_scan_command(CLI::App& app);

}  // namespace adit::client
