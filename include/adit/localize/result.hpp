#pragma once
// What a caller gets back from Localizer::localize (DESIGN.md, "Localization result").
// Frames: the map frame is the map package's (grid east, north, up, metres, offset from
// the package's double origin); T_map_scan takes the uploaded scan's points into it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace adit::localize {

/// Why a scan was not localized. `none` when localized.
enum class Reason { none, ambiguous, degenerate, no_overlap, too_few_points, timeout };
std::string_view reason_name(Reason r);

/// A pose expressed in the map's CRS.
struct GridPose {
  std::string crs;  ///< e.g. "EPSG:5186"
  double easting = 0, northing = 0, height = 0;
  double latitude_deg = 0, longitude_deg = 0;
  double heading_grid_deg = 0;  ///< clockwise from grid north
  double heading_true_deg = 0;  ///< grid heading + convergence
  double convergence_deg = 0;
  std::string height_datum;  ///< "ellipsoidal" unless a geoid model is configured
};

struct Hypothesis {
  Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
  double score = 0;    ///< verification score, higher is better
  double fitness = 0;  ///< share of scan points within the tight distance of the map
  double inlier_rmse_m = 0;
  int inliers = 0;
  double free_space_violation = 0;  ///< share of scan rays passing through map rock
  double residual_sigma_m = 0;      ///< robust sigma of its residuals past the band
};

/// What the Localizer measured of the scan and the map (registration/surface_stats.hpp) and
/// the verification band it derived from them.
struct Measured {
  double scan_spacing_m = 0;   ///< median nearest-neighbour distance in the fine cloud
  double scan_noise_m = 0;     ///< robust sigma of the scan's points about local planes
  double map_noise_m = 0;      ///< the same of the map, recorded at pack time
  double scan_residual_m = 0;  ///< robust sigma of fine points against the scan's coarse planes
  double map_residual_m = 0;   ///< the same of the map, recorded at pack time
  double fit_sigma_m = 0;      ///< sqrt((scan^2 + map^2) / 2) of the residuals: a true fit's
  double band_m = 0;           ///< verification distance used
  double band_seen_m = 0;      ///< band_sigmas x the first best fit's residual sigma
};

struct Quality {
  Measured measured;
  double inlier_rmse_m = 0;
  double fitness = 0;
  int inliers = 0;
  Eigen::Matrix<double, 6, 6> covariance =
      Eigen::Matrix<double, 6, 6>::Zero();  ///< x y z roll pitch yaw; m², rad²
  std::vector<std::string>
      degenerate_directions;  ///< e.g. "x", "yaw", or an axis like "along 0.71,0.70,0.00"
};

struct TimedPose {
  double t = 0;
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  GridPose grid;
};

struct StageTime {
  std::string stage;
  double ms = 0;
};

struct LocalizationResult {
  std::string map_name;
  std::string map_version;  ///< the package checksum
  bool localized = false;
  Reason reason = Reason::none;
  std::string detail;  ///< human-readable explanation of the verdict

  Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
  GridPose pose_grid;
  Quality quality;
  std::vector<Hypothesis> hypotheses;  ///< best first, distinct
  double ambiguity_ratio = 0;          ///< score of the 2nd / score of the 1st (0 when only one)

  std::vector<TimedPose> trajectory;  ///< the uploaded trajectory in the map frame and grid
  std::optional<TimedPose> latest;

  std::vector<StageTime> timing;  ///< per stage, in order
  double total_ms = 0;
};

}  // namespace adit::localize
