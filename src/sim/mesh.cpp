#include "adit/sim/mesh.hpp"

#include <cmath>
#include <stdexcept>

namespace adit::sim {

void add_box(TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Matrix3d& half_axes,
             PointLabel label, int drift) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    mesh.add_vertex((centre + half_axes * s).cast<float>());
  }
  static constexpr int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                      {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh.add(base + f[0], base + f[1], base + f[2], label, drift);
    mesh.add(base + f[0], base + f[2], base + f[3], label, drift);
  }
}

void add_tube(TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& path, double radius,
              int sides, PointLabel label, int drift) {
  if (path.size() < 2 || sides < 3) throw std::invalid_argument("add_tube: degenerate tube");
  const int base = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector3d t =
        (path[std::min(i + 1, path.size() - 1)] - path[i == 0 ? 0 : i - 1]).normalized();
    Eigen::Vector3d a = t.cross(Eigen::Vector3d::UnitZ());
    if (a.norm() < 1e-6) a = t.cross(Eigen::Vector3d::UnitX());
    a.normalize();
    const Eigen::Vector3d b = t.cross(a);
    for (int k = 0; k < sides; ++k) {
      const double phi = 2.0 * M_PI * k / sides;
      mesh.add_vertex((path[i] + radius * (std::cos(phi) * a + std::sin(phi) * b)).cast<float>());
    }
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    for (int k = 0; k < sides; ++k) {
      const int a0 = base + static_cast<int>(i) * sides + k;
      const int a1 = base + static_cast<int>(i) * sides + (k + 1) % sides;
      mesh.add(a0, a0 + sides, a1 + sides, label, drift);
      mesh.add(a0, a1 + sides, a1, label, drift);
    }
}

}  // namespace adit::sim
