#include "adit/localize/grid_pose.hpp"

#include <cmath>

namespace adit::localize {
namespace {

double wrap_degrees(double d) {
  d = std::fmod(d, 360.0);
  return d < 0 ? d + 360.0 : d;
}

}  // namespace

GridPose to_grid_pose(const Eigen::Isometry3d& T_map_sensor, const Eigen::Vector3d& map_origin,
                      const geo::Crs& crs) {
  GridPose g;
  const Eigen::Vector3d grid = map_origin + T_map_sensor.translation();
  g.crs = crs.code();
  g.easting = grid.x();
  g.northing = grid.y();
  g.height = grid.z();
  const geo::Geographic geo = crs.to_geographic(grid);
  g.latitude_deg = geo.lat_deg;
  g.longitude_deg = geo.lon_deg;
  const Eigen::Vector3d forward = T_map_sensor.linear().col(0);
  g.heading_grid_deg = wrap_degrees(std::atan2(forward.x(), forward.y()) * 180.0 / M_PI);
  g.convergence_deg = crs.convergence_deg(grid);
  g.heading_true_deg = wrap_degrees(g.heading_grid_deg + g.convergence_deg);
  g.height_datum = "ellipsoidal";
  return g;
}

}  // namespace adit::localize
