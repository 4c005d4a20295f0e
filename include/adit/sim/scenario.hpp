#pragma once
// A whole simulated scenario written to a folder: the mine, a mapping run and the map
// accumulated from it (mapping frame and grid), ground control points, and local
// sections per sensor and length (plus negatives from drifts not in the map), all
// described by manifest.json. Same config -> byte-identical files.
//
// Frames (see manifest "frames"):
//   mine    - the simulator's internal frame (never written except through the others)
//   mapping - the mapping run's own frame: origin and axes of its first pose, z up
//   grid    - UTM zone 52N easting, northing, ellipsoidal height (EPSG:32652)
//   map     - grid minus manifest "map_origin" (the map clouds' LAS offset), metres
// T_map_scan takes a section's local cloud (frame of its first pose) into `map`.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "adit/sim/mine_mesh.hpp"

namespace adit::sim {

struct ScenarioConfig {
  std::string preset = "demo";
  std::uint64_t seed = 1;
  MeshConfig mesh;                       ///< resolution 0.15 m (0.3 m for `large`)
  std::string mapping_sensor = "vlp16";  ///< on a vehicle
  double map_voxel_m = 0.15;             ///< map cloud spacing
  double map_frame_spacing_m = 2.5;      ///< mapping frames accumulated into the map
  bool mapping_raw = false;              ///< write every mapping frame and the mapping IMU
  std::vector<std::string> sensors = {"vlp16", "zeb_revo", "ipad"};
  std::vector<double> lengths_m = {10, 20, 30};
  int sections = 0;           ///< 0: one per sensor and length; else this many, cycling
  int negative_sections = 2;  ///< sections on drifts not in the map
  double negative_length_m = 20;
  double local_voxel_m = 0.05;  ///< local cloud spacing (0 keeps every point)
  /// > 0: every sensor's Gaussian range noise (m, 1 sigma), the mapping run's included;
  /// 0: each sensor's own (sensor.hpp).
  double range_sigma_m = 0;
  /// Which sections get raw frames and IMU: "all", "none", or a section id.
  std::string raw_frames = "all";
  int flash_frame_stride = 6;      ///< flash sensor: keep every n-th frame (60 Hz -> 10 Hz)
  double trajectory_rate_hz = 20;  ///< section and mapping TUM pose rate
  int gcp_count = 12;
  double gcp_sigma_m = 0.015;  ///< survey noise per grid axis
  bool dust = true;
  bool movers = true;  ///< people and a vehicle in the sections (not in the mapping run)
  /// > 0: the map predates new excavation. Every dead-end heading advanced this many metres
  /// after the mapping run: the map holds the old face and nothing past it, and every map
  /// section is taken across an old face (negatives unchanged).
  double excavation_m = 0;
  int num_threads = 2;
};

/// Called from the calling thread between steps: stage name, done, total.
using ProgressFn =
    std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

struct ScenarioSummary {
  std::filesystem::path manifest;
  std::size_t triangles = 0;
  std::size_t map_points = 0;
  std::size_t sections = 0;
  std::size_t rays = 0;
  double mapping_length_m = 0;
};

/// Throws std::invalid_argument for a bad config (naming the field) and
/// adit::io::WriteError or std::filesystem errors when the folder cannot be written.
ScenarioSummary generate_scenario(const ScenarioConfig& config, const std::filesystem::path& out,
                                  const ProgressFn& progress = {});

/// The mapping run's route: legs through every in-map drift (branches out and back).
std::vector<std::vector<Eigen::Vector3d>> mapping_route(const MineLayout& layout,
                                                        double end_margin_m);

}  // namespace adit::sim
