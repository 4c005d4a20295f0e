#pragma once
// Surface normals by PCA over a radius neighbourhood, and their orientation.
//
// The neighbourhood of a point is the `max_neighbors` points nearest to it among those
// strictly within `radius` (a true radius search with a cap; the point itself counts).
// The normal is the covariance's smallest eigenvector; curvature is the surface
// variation lambda_min / (lambda_0 + lambda_1 + lambda_2), in [0, 1/3].
// A point with fewer than `min_neighbors` neighbours, or whose neighbours are (nearly)
// collinear, gets an invalid normal: NaN components, NaN curvature, valid[i] == 0.
// Orientation functions leave invalid normals NaN.

#include <cstdint>
#include <vector>

#include "adit/registration/types.hpp"

namespace adit::registration {

struct NormalConfig {
  float radius = 1.0f;      ///< m (the paper: 2 x the 0.5 m voxel)
  int max_neighbors = 100;  ///< nearest neighbours kept within the radius
  int min_neighbors = 5;    ///< fewer (the point included) -> invalid normal
  int num_threads = 2;      ///< >= 1; the result does not depend on it
};

struct NormalEstimate {
  Normals normals;                  ///< unit length; sign arbitrary until oriented
  std::vector<float> curvature;     ///< lambda_min / sum of eigenvalues; NaN if invalid
  std::vector<std::uint8_t> valid;  ///< 1 = valid normal, 0 = invalid (NaN)
  int num_invalid = 0;
};

/// Unoriented normals. Throws std::invalid_argument on non-finite points or bad config.
NormalEstimate estimate_normals(const Points& points, const NormalConfig& config = {});

/// Sensor positions, in the points' frame (m).
struct Viewpoints {
  std::vector<Eigen::Vector3f> positions;
  /// Optional per-point index into `positions` (e.g. the pose that recorded the point);
  /// empty: each point uses the position nearest to it in space.
  std::vector<int> point_viewpoint;
};

/// Flips each normal so that it points toward its viewpoint: n . (v - p) >= 0.
Normals orient_toward_viewpoints(const Points& points, const Normals& normals,
                                 const Viewpoints& viewpoints);

/// Flips each normal toward one point (e.g. a single scan's sensor origin).
Normals orient_toward_point(const Points& points, const Normals& normals,
                            const Eigen::Vector3f& viewpoint);

/// Orientation without a known viewpoint: toward the drift's interior. The cloud is cut
/// into cubes of `cell_size`; for each occupied cube the local interior point is the
/// centroid of all points within `radius` of the cube's centroid. Choose `radius` larger
/// than the drift's width so that the ball spans the cross-section: the centroid then lies
/// inside the drift, on the open side of every wall, floor, roof and face point of that
/// cube. (Projecting onto the cross-section would lose the sign of face normals, which
/// point along the axis.) Normals of convex objects inside the drift (pipes, equipment)
/// facing away from the centre are flipped wrongly; chambers wider than `radius` are not
/// handled.
struct InteriorConfig {
  float radius = 6.0f;     ///< m, > the drift's width
  float cell_size = 2.0f;  ///< m
};

Normals orient_toward_interior(const Points& points, const Normals& normals,
                               const InteriorConfig& config = {});

}  // namespace adit::registration
