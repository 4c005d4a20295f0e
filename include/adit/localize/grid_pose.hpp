#pragma once
// A pose in the map frame expressed in the map's CRS: easting, northing, height,
// latitude, longitude, grid and true heading.

#include <Eigen/Geometry>

#include "adit/geo/crs.hpp"
#include "adit/localize/result.hpp"

namespace adit::localize {

/// `T_map_sensor` in the map frame, whose (0,0,0) is `map_origin` in grid coordinates.
/// Heading is that of the sensor's x axis projected on the horizontal, degrees clockwise
/// from grid north in [0, 360); true heading adds the meridian convergence.
GridPose to_grid_pose(const Eigen::Isometry3d& T_map_sensor, const Eigen::Vector3d& map_origin,
                      const geo::Crs& crs);

}  // namespace adit::localize
