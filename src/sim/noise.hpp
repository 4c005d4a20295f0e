#pragma once
// Seeded 3-D value noise (lattice hash, quintic fade): smooth, not periodic, in [-1, 1].

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "adit/sim/random.hpp"

namespace adit::sim::detail {

inline double lattice(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t seed) {
  std::uint64_t h = mix64(seed ^ static_cast<std::uint64_t>(x) * 0x8CB92BA72F3D8DD7ull);
  h = mix64(h ^ static_cast<std::uint64_t>(y) * 0xD6E8FEB86659FD93ull);
  h = mix64(h ^ static_cast<std::uint64_t>(z) * 0xA0761D6478BD642Full);
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
}

inline double fade(double t) {
  return t * t * t * (t * (t * 6 - 15) + 10);
}

inline double value_noise(const Eigen::Vector3d& p, std::uint64_t seed) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto x = static_cast<std::int64_t>(fx), y = static_cast<std::int64_t>(fy),
             z = static_cast<std::int64_t>(fz);
  const double u = fade(p.x() - fx), v = fade(p.y() - fy), w = fade(p.z() - fz);
  double c[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      c[i][j] = lattice(x + i, y + j, z, seed) * (1 - w) + lattice(x + i, y + j, z + 1, seed) * w;
  const double c0 = c[0][0] * (1 - v) + c[0][1] * v;
  const double c1 = c[1][0] * (1 - v) + c[1][1] * v;
  return c0 * (1 - u) + c1 * u;
}

}  // namespace adit::sim::detail
