#pragma once
// What a cloud is, measured: how far apart its points lie and how far they scatter about
// their surface. The Localizer derives its verification band, residual test and covariance
// sigma from these figures of map and scan instead of from one simulator's constants.
//
// Spacing: a point's distance to its nearest other point. Noise: a point's distance to the
// plane fitted to its neighbours within a radius (the point itself left out), as a robust
// sigma. Residual: what verification measures, taken within one cloud: a fine point's
// distance to the tangent plane of its nearest other point of the coarse cloud. A true fit's
// residual holds the scan's noise, the map's and the surface's roughness between samples
// once each; each cloud's own residual holds its noise twice and the roughness once, so the
// two clouds' residuals combine into a true fit's (fit_sigma).

#include <vector>

#include "adit/registration/point_index.hpp"
#include "adit/registration/types.hpp"

namespace adit::registration {

struct SurfaceStatsConfig {
  int max_samples = 20'000;  ///< points measured, evenly spread over the cloud (0: all)
  /// Plane radius (m) = max(min_radius, radius_spacings x median spacing): about 20 points
  /// on a surface sampled at that spacing, few enough that a drift's curvature stays small.
  double min_radius = 0.5;
  double radius_spacings = 2.5;
  int min_neighbors = 6;  ///< fewer (the point excluded): not measured
  int max_neighbors = 40;
  /// Neighbourhoods flatter than this along their second axis (lambda_mid / lambda_max) lie
  /// on a line (a scan ring, an edge), not a surface: not measured.
  double min_planarity = 0.05;
  /// Residuals up to this (m) enter the core fit: three of the configured 0.1 m bands.
  double residual_window = 0.3;
};

struct SurfaceStats {
  int samples = 0;           ///< points whose spacing was measured
  double spacing_m = 0;      ///< median nearest-neighbour distance
  double spacing_p90_m = 0;  ///< its 90th percentile (the cloud's sparse parts)
  int noise_samples = 0;     ///< points whose neighbourhood was a surface
  double radius_m = 0;       ///< plane radius used
  double noise_m = 0;        ///< robust sigma (1.4826 x median |r|) of plane residuals
  double noise_p90_m = 0;    ///< 90th percentile of |r|
  int residual_samples = 0;  ///< fine points with a coarse neighbour with a normal
  double residual_m = 0;     ///< core sigma of fine-to-coarse plane distances (core_sigma)
};

/// Deterministic: the sample is every (n / max_samples)-th point.
SurfaceStats measure_surface(const PointIndex& index, const SurfaceStatsConfig& config = {});

/// One point per `cell` (m; 0: all), nearest each cell's centre, no isolated-point removal:
/// the cells map and scan are measured on.
Points thinned(const Points& points, double cell);

/// The points thinned to one per `cell` (m; 0: as they are) and measured: how the Localizer
/// measures its fine clouds, so map and scan figures compare. Throws on non-finite points.
SurfaceStats measure_thinned(const Points& points, double cell,
                             const SurfaceStatsConfig& config = {});

/// Fills `stats.residual_*`: every (n / max_samples)-th fine point's distance to the plane of
/// its nearest coarse point within `max_distance` (m), that point itself excluded.
void measure_residual(const Points& fine, const PointIndex& coarse, const Normals& coarse_normals,
                      double max_distance, SurfaceStats& stats,
                      const SurfaceStatsConfig& config = {});

/// The sigma of a residual distribution's core: |r| in [0, window] as a half-normal (the
/// surface) beside a uniform background (dust, edges, what the other cloud lacks), fitted by
/// EM from `start` on at most 2000 of them; 0 with fewer than 10. A median follows the
/// background once it is a large share (iPad scans are about half dust).
double core_sigma(const std::vector<float>& r, double window, double start);

/// The sigma of a true fit's residuals between two measured clouds:
/// sqrt((a.residual^2 + b.residual^2) / 2).
double fit_sigma(const SurfaceStats& a, const SurfaceStats& b);

}  // namespace adit::registration
