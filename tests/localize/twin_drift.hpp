#pragma once
// Twin drifts for the tests: a drift with a niche, a side stub and a block, and a map that
// holds it twice, kTwinOffset apart.

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "adit/cloud.hpp"

namespace adit::test {

inline const Eigen::Vector3d kGridOrigin(300000.0, 700000.0, 100.0);
inline const Eigen::Vector3d kTwinOffset(0.0, 40.0, 0.0);

// Walls, floor and arched roof of a 4 m wide drift along x from 0 to `length`, with a niche,
// a block and a side stub so that places along it differ; spacing `step`, 1 cm noise.
inline std::vector<Eigen::Vector3d> drift(double length, double step, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  auto add = [&](double x, double y, double z) {
    pts.emplace_back(x + noise(rng), y + noise(rng), z + noise(rng));
  };
  for (double x = 0; x <= length; x += step) {
    const bool niche = x > 12 && x<16, stub = x> 30 && x < 34;
    for (double u = -2.0; u <= 2.0; u += step) {
      add(x, u, 0.0);                                       // floor
      add(x, u, 3.5 + 0.5 * (1 - u * u / 4));               // arched roof
      add(x, 2.0 + (niche ? 1.5 : 0.0), 1.75 + u * 0.875);  // left wall (set back at the niche)
      if (!stub) add(x, -2.0, 1.75 + u * 0.875);            // right wall, open at the stub
    }
  }
  for (double y = -2.0; y >= -8.0; y -= step)  // the stub: a 4 m wide opening, 6 m deep
    for (double h = 0; h <= 3.5; h += step) add(30.0, y, h), add(34.0, y, h);
  for (double z = 0; z <= 2.0; z += step)  // a block by the right wall
    for (double t = 0; t <= 1.0; t += step) add(45.0 + t, -1.2, z), add(45.0, -2.0 + t * 0.8, z);
  return pts;
}

// The map: the drift and its copy kTwinOffset away.
inline PointCloud twin_map(const std::vector<Eigen::Vector3d>& drift_points) {
  PointCloud map_cloud;
  map_cloud.origin = kGridOrigin;
  for (const auto& p : drift_points) {
    map_cloud.points.push_back(p.cast<float>());
    map_cloud.points.push_back((p + kTwinOffset).cast<float>());
  }
  return map_cloud;
}

// The scan: the first copy within 10 m (horizontally) of T_local_scan's origin, in the
// scan frame.
inline PointCloud scan_of_first_copy(const std::vector<Eigen::Vector3d>& drift_points,
                                     const Eigen::Isometry3d& T_local_scan) {
  PointCloud scan;
  const Eigen::Isometry3d T_scan_local = T_local_scan.inverse();
  for (const auto& p : drift_points)
    if ((p - T_local_scan.translation()).head<2>().norm() < 10.0)
      scan.points.push_back((T_scan_local * p).cast<float>());
  return scan;
}

}  // namespace adit::test
