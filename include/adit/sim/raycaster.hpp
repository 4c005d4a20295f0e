#pragma once
// Ray casting against a triangle mesh with Embree 3. Casting is const and thread-safe.

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "adit/sim/mesh.hpp"

namespace adit::sim {

struct RayHit {
  bool hit = false;
  float distance = 0.0f;                             ///< along the unit direction, m
  std::uint32_t triangle = 0;                        ///< index into the mesh's triangles
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< unit geometric normal, facing the ray
};

class RayCaster {
 public:
  /// Builds the acceleration structure; the mesh is copied. Throws std::runtime_error
  /// when Embree cannot be initialised.
  explicit RayCaster(const TriangleMesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// First hit along origin + t * direction for t in [t_near, t_far]; direction unit.
  RayHit cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_near,
              float t_far) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit::sim
