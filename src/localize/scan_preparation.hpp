#pragma once
// The query side of localization: a scan (+ trajectory) cut to a coarse cloud with
// oriented normals and FPFH, and a fine cloud with oriented normals, in the scan's
// offset frame (its float offsets from its origin).

#include "adit/cloud.hpp"
#include "adit/localize/free_space.hpp"
#include "adit/localize/localizer_config.hpp"
#include "adit/registration/surface_stats.hpp"
#include "adit/trajectory.hpp"

namespace adit::localize::detail {

struct PreparedScan {
  registration::Points coarse, fine;
  registration::Points fine_icp;    ///< the fine cloud thinned to the config's icp_max_points
  registration::Points coarse_icp;  ///< the coarse cloud thinned to icp_coarse_max_points
  registration::Normals coarse_normals, fine_normals;
  registration::FpfhResult features;  ///< of the coarse cloud
  RayOrigins origins;                 ///< trajectory positions (offset frame); may be empty
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< of the coarse cloud
  double radius = 0;           ///< m, largest distance of a coarse point from the centroid
  std::string orientation;     ///< "trajectory" or "interior"
  double points_per_cell = 1;  ///< fine points per correlation cell
  registration::SurfaceStats surface;  ///< of the fine cloud (as the map's at pack time)
  double ms_downsample = 0, ms_normals = 0, ms_fpfh = 0, ms_measure = 0;
  /// The middle trajectory position (offset frame), without a trajectory the centroid.
  Eigen::Vector3d middle() const {
    return origins.positions.empty()
               ? centroid
               : origins.positions[origins.positions.size() / 2].cast<double>();
  }
};

PreparedScan prepare_scan(const PointCloud& scan, const Trajectory& trajectory,
                          const LocalizerConfig& config);

}  // namespace adit::localize::detail
