#pragma once
// The mine surface as one triangle mesh: rock and infrastructure, each triangle tagged
// with what it is and which drift it belongs to. Mine frame coordinates, metres.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "adit/cloud.hpp"

namespace adit::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<PointLabel> labels;       ///< per triangle: rock or infrastructure
  std::vector<std::int32_t> drift_ids;  ///< per triangle: index into MineLayout::drifts

  std::size_t size() const { return triangles.size(); }
  /// Appends a triangle; vertex indices must already exist.
  void add(int a, int b, int c, PointLabel label, int drift) {
    triangles.emplace_back(a, b, c);
    labels.push_back(label);
    drift_ids.push_back(drift);
  }
  int add_vertex(const Eigen::Vector3f& v) {
    vertices.push_back(v);
    return static_cast<int>(vertices.size()) - 1;
  }
};

/// Appends an oriented box (centre, axes as columns scaled to half extents).
void add_box(TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Matrix3d& half_axes,
             PointLabel label, int drift);

/// Appends a tube of `radius` with `sides` facets around the polyline `path` (open ends).
void add_tube(TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& path, double radius,
              int sides, PointLabel label, int drift);

}  // namespace adit::sim
