#pragma once
// What moves or floats in a drift: people and a vehicle walking/driving back and forth
// along floor paths, and mist/dust clouds that return scattered points.

#include <Eigen/Core>
#include <vector>

namespace adit::sim {

struct DustCloud {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius_m = 1.5;
  double returns_per_m = 0.15;  ///< chance per metre of ray inside the cloud to return
};

struct MovingObject {
  enum class Shape { person, vehicle };
  Shape shape = Shape::person;
  std::vector<Eigen::Vector3d> path;  ///< floor points; the object goes back and forth
  double speed_mps = 1.2;
  double phase_s = 0.0;
  // person: vertical cylinder; vehicle: box (length along its heading)
  double radius_m = 0.25, height_m = 1.75;
  double length_m = 5.5, width_m = 2.2, vehicle_height_m = 2.4;

  struct Placement {
    Eigen::Vector3d floor;    ///< point on the floor under the object's centre
    Eigen::Vector3d heading;  ///< unit horizontal
  };
  Placement at(double t) const;
  /// Distance along the unit ray to the object at time t; +inf when it misses.
  double intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t) const;
  /// Distance from p to the object's surface at time t (0 on the surface).
  double surface_distance(const Eigen::Vector3d& p, double t) const;
};

/// The entry and exit distances of a unit ray through a sphere; false when it misses.
bool ray_sphere(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Eigen::Vector3d& c,
                double r, double& t0, double& t1);

}  // namespace adit::sim
