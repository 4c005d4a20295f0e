#pragma once
// Georeferencing: the transform from a mapping frame (SLAM metres) to a grid, fitted to
// ground control points.
//
// Models (grid = s * R * map + t):
//   rigid         s = 1
//   similarity    s estimated (Umeyama); expect the grid's combined factor, e.g. -300 ppm
//   scaled_rigid  s fixed to the site's combined scale factor (point scale x elevation
//                 factor R/(R+h) at the control points' centroid, from the CRS)
// The scale applies to all three axes (a 7-parameter similarity).
//
// Residuals are observed minus computed: grid - T(map), in E, N, H and 3-D.
// Outliers: a point whose leave-one-out residual exceeds both outlier_sigma_factor x
// the robust sigma (1.4826 x median of the leave-one-out 3-D residuals) and
// outlier_floor is flagged and left out of the fit; the test repeats, one point at a
// time (the worst first), while at least min_fit_points would remain and fewer than
// half the points are flagged.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "adit/geo/control_points.hpp"
#include "adit/geo/crs.hpp"

namespace adit::geo {

enum class GeorefModel { rigid, similarity, scaled_rigid };

std::string_view model_name(GeorefModel m);
/// "rigid", "similarity", "scaled-rigid" (also "scaled_rigid"); throws GeorefError otherwise.
GeorefModel parse_model(std::string_view name);

struct GeorefConfig {
  GeorefModel model = GeorefModel::similarity;
  double outlier_sigma_factor = 3.0;  ///< x robust sigma of leave-one-out residuals
  double outlier_floor = 0.05;        ///< m; residuals below it are never outliers
  bool exclude_outliers = true;       ///< refit without flagged points
  double min_spread = 0.5;            ///< m; 2nd singular value / sqrt(n) below it = collinear
  double max_scale_deviation = 0.02;  ///< |s - 1| above it: wrong unit (mm, feet, km)
  double swap_improvement = 5.0;      ///< swapped E/N fits this many times better: refuse
  double swap_min_rms = 0.5;          ///< m; a fit already this good is never a swap
};

/// grid = scale * rotation * map + translation.
struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator()(const Eigen::Vector3d& map) const {
    return scale * (rotation * map) + translation;
  }
  Eigen::Matrix4d matrix() const;
};

struct Residual {
  Eigen::Vector3d enh = Eigen::Vector3d::Zero();  ///< E, N, H components, m
  double norm3d = 0.0;                            ///< m
};

struct ControlPointResult {
  std::string id;
  bool check = false;    ///< a held-out check point (never in the fit)
  bool outlier = false;  ///< flagged and left out of the fit
  Residual residual;     ///< against the final fit
  /// Against a fit without this point (for check points and outliers: the final fit);
  /// empty when the remaining points cannot be fitted (fewer than 3, collinear).
  std::optional<Residual> leave_one_out;
};

struct GeorefResult {
  GeorefModel model = GeorefModel::similarity;
  Similarity T_grid_map;
  double scale_ppm = 0.0;             ///< (scale - 1) x 1e6
  double site_combined_factor = 1.0;  ///< CRS point scale x elevation factor at the centroid
  double site_point_scale = 1.0;
  double site_elevation_factor = 1.0;
  Eigen::Vector3d site_grid = Eigen::Vector3d::Zero();  ///< centroid of the fitted points
  double rms_fit = 0.0;                                 ///< m, 3-D, points in the fit
  double rms_horizontal = 0.0;
  double rms_vertical = 0.0;
  double rms_leave_one_out = 0.0;  ///< m, 3-D, over points in the fit that have one
  double rms_check = 0.0;          ///< m, 3-D, over check points (0 when none)
  double robust_sigma = 0.0;       ///< m, of the leave-one-out residuals
  int fitted_points = 0;
  int check_points = 0;
  int outliers = 0;
  std::vector<ControlPointResult> points;  ///< in input order
};

/// Fits the model; throws GeorefError for fewer than 3 usable points, duplicate ids,
/// collinear points, coordinates that look like the wrong unit or swapped E/N.
GeorefResult fit_georef(const std::vector<ControlPoint>& points, const Crs& crs,
                        const GeorefConfig& config = {});

/// The bare least-squares fit (Umeyama) of grid = s R map + t: `fixed_scale` fixes s
/// (1 for rigid), nullopt estimates it. Needs >= 3 points of equal count (unchecked
/// for geometry: fit_georef does that).
Similarity fit_similarity(const std::vector<Eigen::Vector3d>& map,
                          const std::vector<Eigen::Vector3d>& grid,
                          std::optional<double> fixed_scale);

}  // namespace adit::geo
