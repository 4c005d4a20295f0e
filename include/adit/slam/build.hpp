#pragma once
// `adit-map build` as a library call: read a folder of raw frames (and an IMU CSV), run
// the mapping (mapping.hpp), and write the map beside its trajectory. The I/O edge of the
// back end; progress goes to a callback, nothing is printed.
//
// Outputs in OUT_DIR (the mapping frame: the first frame's sensor frame, metres):
//   map.<ext>                 - the map cloud (las, ply or pcd); each point's `time` is
//                               the time of the first keyframe that saw it
//   trajectory.tum            - the optimized T_map_sensor per frame (for georef --apply
//                               --trajectory and pack --trajectory)
//   odometry_trajectory.tum   - the same before loop closure and optimization
//   report.json               - keyframes, loop closures accepted and rejected (with why),
//                               loop error before/after, degenerate stretches, final
//                               residuals, wall time against acquisition time

#include <filesystem>
#include <string>
#include <vector>

#include "adit/slam/mapping.hpp"

namespace adit::slam {

struct BuildConfig {
  MappingConfig mapping;
  std::string cloud_format = "las";  ///< las, ply or pcd
};

struct BuildResult {
  MappingResult mapping;
  PointCloud map;
  bool imu = false;
  std::size_t survey_points = 0;
  std::string time_source;
  double acquisition_seconds = 0;  ///< last frame time - first frame time
  double read_seconds = 0;         ///< wall time reading frames
  double wall_seconds = 0;         ///< wall time of the whole build (reading included)
};

/// stage, done, total.
using BuildProgress = MappingProgress;

/// Throws std::runtime_error / adit::io::ReadError naming the bad input (no frames, an
/// unreadable frame, a malformed IMU CSV) and std::invalid_argument for too few survey
/// points.
BuildResult run_build(const std::filesystem::path& frames_dir, const std::filesystem::path& imu_csv,
                      const std::vector<SurveyedPoint>& survey, const BuildConfig& config = {},
                      const BuildProgress& progress = {});

/// Writes map.<ext>, trajectory.tum, odometry_trajectory.tum and report.json (created).
void write_build(const std::filesystem::path& out_dir, const BuildResult& result,
                 const BuildConfig& config = {});

std::string build_report_json(const BuildResult& result);

}  // namespace adit::slam
