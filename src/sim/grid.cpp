#include "adit/sim/grid.hpp"

#include <GeographicLib/TransverseMercator.hpp>
#include <cmath>

#include "adit/sim/random.hpp"

namespace adit::sim {

Eigen::Matrix3d Similarity::rotation() const {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(0, 0) = std::cos(yaw_rad);
  R(0, 1) = -std::sin(yaw_rad);
  R(1, 0) = std::sin(yaw_rad);
  R(1, 1) = std::cos(yaw_rad);
  return R;
}

Eigen::Vector3d Similarity::apply(const Eigen::Vector3d& p) const {
  return scale * (rotation() * p) + translation;
}

Eigen::Matrix4d Similarity::matrix() const {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = scale * rotation();
  M.topRightCorner<3, 1>() = translation;
  return M;
}

GridPlacement make_grid_placement(std::uint64_t seed) {
  Random rng(stream_seed(seed, "grid"));
  GridPlacement g;
  g.latitude_deg = 37.0 + rng.uniform(0.0, 0.3);
  g.longitude_deg = 128.1 + rng.uniform(0.0, 0.05);
  g.ellipsoidal_height_m = rng.uniform(150.0, 250.0);
  const double lon0 = 129.0;  // zone 52
  double x = 0, y = 0, gamma = 0, k = 1;
  GeographicLib::TransverseMercator::UTM().Forward(lon0, g.latitude_deg, g.longitude_deg, x, y,
                                                   gamma, k);
  g.point_scale = k;
  g.convergence_deg = gamma;
  g.elevation_factor = 6371000.0 / (6371000.0 + g.ellipsoidal_height_m);
  g.mine_azimuth_deg = rng.uniform(0.0, 360.0);
  g.mine_to_grid.scale = g.point_scale * g.elevation_factor;
  // x axis at grid bearing A (clockwise from grid north): yaw from grid east = 90 - A.
  g.mine_to_grid.yaw_rad = (90.0 - g.mine_azimuth_deg) * M_PI / 180.0;
  g.mine_to_grid.translation = Eigen::Vector3d(500000.0 + x, y, g.ellipsoidal_height_m);
  return g;
}

}  // namespace adit::sim
