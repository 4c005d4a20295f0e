#pragma once
// Free-space consistency: a hypothesis that sends the scan's rays through the map's rock
// is wrong. The map's surface is a set of occupied voxels; a ray from the sensor to a scan
// point that crosses an occupied voxel well before its end passed through rock (or, read
// the other way, the map has a wall inside space the scan saw empty).

#include <Eigen/Geometry>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "adit/registration/types.hpp"

namespace adit::localize {

/// The measurements behind these defaults: docs/calibration-history.md.
struct FreeSpaceConfig {
  /// m, edge of the occupancy voxels. Coarse voxels swell thin or small things in the map
  /// (something there while it was mapped and gone by scan time, pipes under the roof) into
  /// a halo that rays grazing past them "cross": at coarser voxels true poses lost to it.
  double voxel = 0.2;
  double skip_start = 0.5;  ///< m of each ray ignored next to the sensor
  double skip_end = 1.0;    ///< m of each ray ignored before its end point (the wall it hit)
  int max_rays = 600;       ///< rays tested per hypothesis (evenly strided over the scan)
  /// Rays meeting their surface at a grazing angle run inside its voxels for metres before
  /// they end; only rays with |cos(ray, normal)| at least this are tested (when normals exist).
  double min_incidence_cos = 0.5;
};

/// The key of the voxel of edge `voxel` (m) holding p (coordinates within +-2^20 voxels).
std::uint64_t voxel_key(const Eigen::Vector3d& p, double voxel);

/// Occupied voxels of the map, built once; lookups are const and thread-safe.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  OccupancyGrid(const registration::Points& map_points, double voxel);
  bool occupied(const Eigen::Vector3d& p) const;
  double voxel() const { return voxel_; }
  std::size_t size() const { return keys_.size(); }

 private:
  double voxel_ = 0.5;
  std::unordered_set<std::uint64_t> keys_;
};

/// A sensor position for each scan point, in the scan's frame.
struct RayOrigins {
  std::vector<Eigen::Vector3f> positions;
  std::vector<int> point_origin;  ///< per point index into positions; empty: nearest position
};

/// Share of tested rays (0..1) that cross occupied map voxels under T_map_scan.
/// `normals` (scan frame) is empty or one per point (NaN: ray not tested).
/// Returns 0 when there are no ray origins (nothing to test).
double free_space_violation(const registration::Points& scan, const registration::Normals& normals,
                            const RayOrigins& origins, const Eigen::Isometry3d& T_map_scan,
                            const OccupancyGrid& grid, const FreeSpaceConfig& config = {});

}  // namespace adit::localize
