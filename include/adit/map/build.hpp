#pragma once
// The pack pipeline: a map cloud in grid coordinates (+ its mapping trajectory) ->
// MapContents: downsampling, oriented normals, FPFH, an OctoMap of occupied and free
// space. The map frame's origin is the cloud's bounding-box centre rounded to whole
// metres, so float offsets stay small and voxels align with whole grid metres.
//
// Normals are oriented toward the sensor: with a trajectory, toward the pose nearest in
// time to each point (when the cloud has per-point times inside the trajectory's span),
// else the pose nearest in space; without a trajectory, toward the drift's interior
// (registration::orient_toward_interior). Points whose normal cannot be estimated are
// dropped. Free space is carved by rays from each point's viewpoint (only with a
// trajectory); without one the octree holds occupied cells only.

#include <functional>
#include <string>
#include <string_view>

#include "adit/cloud.hpp"
#include "adit/map/package.hpp"
#include "adit/registration/downsample.hpp"
#include "adit/registration/fpfh.hpp"
#include "adit/registration/normals.hpp"
#include "adit/registration/surface_stats.hpp"
#include "adit/trajectory.hpp"

namespace adit::map {

struct BuildConfig {
  registration::DownsampleConfig downsample;  ///< voxel 0.5 m by default
  registration::NormalConfig normals;         ///< radius 1 m
  registration::FpfhConfig fpfh;              ///< radius 2.5 m
  registration::InteriorConfig interior;      ///< orientation without a trajectory
  double occupancy_resolution = 0.5;          ///< m, OctoMap leaf size; 0 = no occupancy
  double max_ray_length = 40.0;               ///< m, longer rays only mark their end
  /// The map's surface is measured on the input thinned to this cell (m), the Localizer's
  /// fine cell, so that a scan measured at query time compares (surface_stats.hpp).
  double surface_cell = 0.2;
  double surface_search_radius = 0.75;  ///< m, verification's search radius
  registration::SurfaceStatsConfig surface;
  /// Isolated-point removal adapts to the input's spacing: its radius grows to hold on
  /// average isolated_expected x min_neighbors points of a surface sampled at the measured
  /// 90th-percentile spacing (a ball of radius r on a plane at spacing s: pi r^2 / s^2).
  /// A sparse SLAM map keeps its surface, a dense one still loses its dust.
  bool isolated_adapts = true;
  double isolated_expected = 3.0;
};

struct BuildStats {
  std::size_t input_points = 0;
  std::size_t downsampled_points = 0;
  std::size_t isolated_removed = 0;
  std::size_t invalid_normals_dropped = 0;
  std::size_t invalid_features = 0;
  std::string orientation;  ///< "trajectory (time)", "trajectory (nearest pose)", "interior"
  double cell_size = 0.0;   ///< m
  double input_spacing_m = 0, input_spacing_p90_m = 0;  ///< nearest-neighbour distances
  double isolated_radius = 0;                           ///< m, as used
  registration::SurfaceStats surface;                   ///< on the input at surface_cell
  double seconds_measure = 0, seconds_downsample = 0, seconds_normals = 0, seconds_fpfh = 0,
         seconds_occupancy = 0;
};

/// Stage name and the fraction of the whole build done, for a progress display.
using BuildProgress = std::function<void(std::string_view stage, double fraction)>;

/// `cloud` and `trajectory` (may be empty) are in grid coordinates of `crs`. Throws
/// std::invalid_argument for an empty cloud or bad parameters.
MapContents build_map(const PointCloud& cloud, const Trajectory& trajectory, const std::string& crs,
                      const BuildConfig& config = {}, const BuildProgress& progress = {},
                      BuildStats* stats = nullptr);

/// The build parameters as the JSON object stored in the package.
std::string build_config_json(const BuildConfig& config, const BuildStats& stats);

}  // namespace adit::map
