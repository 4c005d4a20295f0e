#pragma once
// Scoring one pose hypothesis on the whole query cloud against the map: how much of the
// scan lies on the map's surface at a tight distance with agreeing normals, how much of
// the scan's extent that support covers, and whether its rays pass through map rock.
// NOTES.md: at 2.5 m any pose that puts a scan inside some tunnel scores well; near the
// sensor noise the true pose separates from look-alikes.

#include <Eigen/Geometry>

#include "adit/localize/free_space.hpp"
#include "adit/registration/point_index.hpp"
#include "adit/registration/types.hpp"

namespace adit::localize {

struct VerificationConfig {
  double distance = 0.10;          ///< m, point-to-plane distance of a supported point
  double search_radius = 0.75;     ///< m, nearest map point considered (map voxel spacing)
  double normal_angle_deg = 30.0;  ///< max angle between scan and map normals (both oriented)
  double coverage_cell = 2.0;      ///< m, cells of the scan used to measure coverage
  double free_space_weight = 1.0;  ///< score *= (1 - weight * violation), floored at 0
  FreeSpaceConfig free_space;
  int num_threads = 2;  ///< the result does not depend on it
};

struct Verification {
  double support = 0;    ///< share of scan points supported (distance and normal)
  double coverage = 0;   ///< share of the scan's occupied coverage cells with support
  double violation = 0;  ///< share of tested rays through map rock
  double rmse = 0;       ///< m, point-to-plane RMS over supported points
  /// m, sigma of the core of the distances up to 3 x `distance` of points whose nearest map
  /// point agrees in normal (a half-normal beside a uniform background): how wide this pose's
  /// residuals are, seen past the band and apart from what the map lacks
  double residual_sigma = 0;
  int supported = 0;
  double score = 0;  ///< support * coverage-weighted * free-space factor, in [0, 1]
};

/// `scan` and `scan_normals` in the scan's frame (normals may have NaN entries: skipped);
/// `map_normals` one per map point.
Verification verify_hypothesis(const registration::Points& scan,
                               const registration::Normals& scan_normals, const RayOrigins& origins,
                               const Eigen::Isometry3d& T_map_scan,
                               const registration::PointIndex& map,
                               const registration::Normals& map_normals,
                               const OccupancyGrid& occupancy,
                               const VerificationConfig& config = {});

}  // namespace adit::localize
