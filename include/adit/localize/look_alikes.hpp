#pragma once
// The map's own look-alikes of a place. Before a fit is called unique, the map is asked
// where else the surface around it fits: the map's descriptors there are matched against
// the rest of the map and a gravity-aligned RANSAC (the map's z is up) finds the
// transforms S (map <- map) that lay that stretch of the map onto another. Each S times
// the fit is then a precise competitor for the verdict. A scan's own descriptors may
// propose only one of two twins (noise, stray points, a handheld sensor's density);
// the map's descriptors at two copies of one place are alike, so this does not depend on
// the scan's luck.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "adit/registration/feature_matching.hpp"
#include "adit/registration/point_index.hpp"
#include "adit/registration/ransac.hpp"

namespace adit::localize {

/// The measurements behind these defaults: docs/calibration-history.md.
struct LookAlikeConfig {
  bool enabled = true;
  /// m: the place is the map's surface this close to the scan's middle (its centroid
  /// without a trajectory), or as far as the scan reaches when that is less. A VLP-16's
  /// rays reach 50 m down a drift, which would make the place most of a small map.
  double radius = 15.0;
  /// m beyond the place's radius: matches nearer than that are the place itself
  double margin = 5.0;
  int max_features = 1000;  ///< the place's descriptors matched, evenly spread
  /// Nearest map descriptors per descriptor: the nearest are the place's own (itself and its
  /// neighbours), so more are asked for than a scan needs.
  int neighbors = 10;
  int min_iterations = 1000;
  int max_validations = 200;
  /// Share of the place's surface within the RANSAC validation distance of the map where S
  /// puts it; below this the other place is not a look-alike. A copy that passes is only a
  /// candidate: it is refined and judged by the verdict like any other. Low enough for a twin
  /// seen from the wrong twin; slides that pass cost only a refinement.
  double min_fitness = 0.85;
  int max_look_alikes = 4;  ///< best distinct S returned
};

/// The map as the look-alike search reads it: its surface and its descriptors.
struct MapDescriptors {
  const registration::PointIndex& index;
  Eigen::Map<const registration::Features> features;  ///< one column per index point
  const std::vector<std::uint8_t>& valid;             ///< per point: the descriptor is usable
  const registration::FeatureIndex& feature_index;
};

/// A look-alike found: S maps the place onto its copy; fitness as in LookAlikeConfig.
struct LookAlike {
  Eigen::Isometry3d T_map_map = Eigen::Isometry3d::Identity();
  double fitness = 0;
};

/// The look-alikes of the map's surface within `radius` of `centre` (map frame), best
/// first. `matching` and `ransac` are the Localizer's; the search overrides the model
/// (gravity-aligned), the sample floor, the validations and the count. Throws
/// std::invalid_argument on a bad config or radius.
std::vector<LookAlike> look_alikes(const MapDescriptors& map, const Eigen::Vector3d& centre,
                                   double radius, const registration::MatchConfig& matching,
                                   const registration::RansacConfig& ransac,
                                   const LookAlikeConfig& config);

}  // namespace adit::localize
