#pragma once
// Where the simulated mine sits on the Earth: a projected grid (UTM zone 52N, EPSG:32652)
// and the similarity that takes the mapping run's frame into it. The grid's point scale
// at the mine and the elevation factor at the mine's height are folded into one uniform
// scale (heights are scaled too, so the transform is an exact similarity).

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace adit::sim {

/// grid = scale * Rz(yaw_rad) * p + translation.
struct Similarity {
  double scale = 1.0;
  double yaw_rad = 0.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const;
  Eigen::Matrix4d matrix() const;
  Eigen::Matrix3d rotation() const;
};

struct GridPlacement {
  int epsg = 32652;
  std::string crs_name = "WGS 84 / UTM zone 52N";
  double latitude_deg = 0, longitude_deg = 0;  ///< of the mine frame's origin
  double ellipsoidal_height_m = 0;             ///< of the mine frame's origin
  double point_scale = 1;                      ///< the projection's scale at the mine
  double elevation_factor = 1;                 ///< R / (R + h), R = 6,371,000 m
  double convergence_deg = 0;                  ///< meridian convergence at the mine
  double mine_azimuth_deg = 0;                 ///< grid bearing of the mine frame's x axis
  Similarity mine_to_grid;                     ///< mine frame -> grid (E, N, H)
};

/// A placement from the seed: latitude ~37 N, ~80 km west of the central meridian
/// (point scale ~ -320 ppm), 150-250 m ellipsoidal height.
GridPlacement make_grid_placement(std::uint64_t seed);

}  // namespace adit::sim
