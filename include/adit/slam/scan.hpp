#pragma once
// `adit scan` as a library call: read a folder of frames (and an IMU CSV), run the
// odometry, accumulate the local cloud, and write the outputs. This is the front end's I/O
// edge (files in, files out); progress goes to a callback, nothing is printed.
//
// Outputs in OUT_DIR:
//   trajectory.tum - T_scan_sensor per frame (scan = the first frame's sensor frame), TUM
//   cloud.<ext>    - the local cloud in the scan frame (las, ply or pcd), each point's `time`
//                    the timestamp of the frame that saw it, so its viewpoint is the
//                    trajectory pose at that time (orient normals toward it)
//   report.json    - frames, distance, frames per second, degenerate stretches with their
//                    extent, and per-frame degeneracy flags

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "adit/cloud.hpp"
#include "adit/slam/odometry.hpp"
#include "adit/trajectory.hpp"

namespace adit::slam {

struct ScanConfig {
  OdometryConfig odometry;
  double cloud_voxel = 0.05;         ///< m, local cloud spacing (first point in a voxel kept)
  double cloud_max_range = 25.0;     ///< m, returns farther than this stay out of the cloud
  std::string cloud_format = "las";  ///< las, ply or pcd
};

struct ScanResult {
  Trajectory trajectory;
  PointCloud cloud;
  std::vector<OdometryFrame> frames;
  std::vector<DegenerateStretch> stretches;
  double distance_m = 0;
  double seconds = 0;  ///< odometry wall time (frame reading excluded)
  double frames_per_second = 0;
  bool imu = false;
  std::string time_source;
  std::size_t map_voxels = 0;  ///< local map size at the end
};

/// done, total frames.
using ScanProgress = std::function<void(std::size_t, std::size_t)>;

/// Runs the front end over `frames_dir` (list_frames) with an optional IMU CSV (empty path:
/// none). Throws std::runtime_error / adit::io::ReadError naming the bad input.
ScanResult run_scan(const std::filesystem::path& frames_dir, const std::filesystem::path& imu_csv,
                    const ScanConfig& config = {}, const ScanProgress& progress = {});

/// Writes trajectory.tum, cloud.<ext> and report.json into `out_dir` (created).
void write_scan(const std::filesystem::path& out_dir, const ScanResult& result,
                const ScanConfig& config = {});

/// The report as JSON text.
std::string scan_report_json(const ScanResult& result);

}  // namespace adit::slam
