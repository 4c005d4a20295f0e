#pragma once
// The cross-section the synthetic drifts of these tests share: 4 m wide, walls 3.5 m high,
// an arched roof 0.5 m higher in the middle.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "adit/cloud.hpp"

namespace adit::test {

/// Calls add(u, z) for each surface point of one slice of the drift (u across it, left
/// positive; z up from the floor), `step` apart: floor, roof, left wall, right wall in turn.
template <typename Add>
void drift_cross_section(Add&& add, double step = 0.1) {
  for (double u = -2.0; u <= 2.0; u += step) {
    add(u, 0.0);
    add(u, 3.5 + 0.5 * (1 - u * u / 4));
    add(2.0, 1.75 + u * 0.875);
    add(-2.0, 1.75 + u * 0.875);
  }
}

/// A straight drift of this cross-section along x from 0 to `length` m, nothing else; 0.1 m
/// spacing, 1 cm noise.
inline std::vector<Eigen::Vector3d> straight_drift(double length, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  for (double x = 0; x <= length; x += 0.1)
    drift_cross_section([&](double u, double z) {
      pts.emplace_back(x + noise(rng), u + noise(rng), z + noise(rng));
    });
  return pts;
}

/// `pts` as a cloud of float offsets from `origin`.
inline PointCloud as_cloud(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& origin) {
  PointCloud c;
  c.origin = origin;
  for (const auto& p : pts) c.points.push_back(p.cast<float>());
  return c;
}

}  // namespace adit::test
