#pragma once
// The part of the map a request may search: everything, a sphere around a prior
// position (grown by the scan's own extent, since the prior locates the scanner and the
// scan reaches beyond it), or a named zone of the package.

#include <string>

#include "adit/cloud.hpp"
#include "adit/localize/localizer.hpp"
#include "adit/map/package.hpp"
#include "adit/trajectory.hpp"

namespace adit::localize {

struct MapRegion {
  bool restricted = false;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< map origin in grid coordinates
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  ///< sphere centre, map frame
  float radius = 0;                                  ///< m
  const map::Zone* zone = nullptr;

  bool contains(const Eigen::Vector3f& map_point) const {
    if (!restricted) return true;
    if (zone) return map::contains(*zone, origin + map_point.cast<double>());
    return (map_point - centre).squaredNorm() <= radius * radius;
  }
};

/// Throws UnusableInput for an unknown zone or a prior that is not finite or positive.
inline MapRegion make_region(const map::MapPackage& map, const LocalizeOptions& o,
                             const PointCloud& scan, const Trajectory& trajectory) {
  MapRegion r;
  r.origin = map.origin();
  if (!o.zone.empty()) {
    r.zone = map.zone(o.zone);
    if (!r.zone) throw UnusableInput("the map has no zone called '" + o.zone + "'");
    r.restricted = true;
    return r;
  }
  if (!o.prior) return r;
  if (!o.prior->grid.allFinite() || !(o.prior->radius_m > 0))
    throw UnusableInput("the prior needs finite grid coordinates and a positive radius");
  // The scan's reach from the sensor: its farthest point from the first pose (or origin).
  Eigen::Vector3f sensor = Eigen::Vector3f::Zero();
  if (!trajectory.empty())
    sensor = (trajectory.poses.front().T.translation() - scan.origin).cast<float>();
  float reach = 0;
  for (const auto& p : scan.points) reach = std::max(reach, (p - sensor).norm());
  r.restricted = true;
  r.centre = (o.prior->grid - map.origin()).cast<float>();
  r.radius = static_cast<float>(o.prior->radius_m) + reach;
  return r;
}

}  // namespace adit::localize
