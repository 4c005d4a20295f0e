#pragma once
// ICP refinement (point-to-plane or point-to-point), Gauss-Newton on SE(3) in the
// parametrisation of information.hpp, with an optional robust kernel (IRLS).

#include <Eigen/Geometry>
#include <cstddef>

#include "adit/registration/information.hpp"
#include "adit/registration/point_index.hpp"
#include "adit/registration/point_to_plane.hpp"
#include "adit/registration/types.hpp"

namespace adit::registration {

enum class IcpMethod { point_to_plane, point_to_point };

struct IcpConfig {
  IcpMethod method = IcpMethod::point_to_plane;
  double max_correspondence_distance = 0.5;  ///< m; also the inlier distance for RMSE/fitness
  int max_iterations = 30;
  double relative_rmse = 1e-6;  ///< stop when |d rmse| / rmse and |d fitness| fall below this
  /// > 0: also stop when a step moves no source point by more than this (m): the step's
  /// translation plus its angle times the source's radius about its frame's origin. Steps far
  /// below the data's noise change no decision; correspondences that flip keep the RMSE
  /// criterion from ever being met.
  double min_step = 0.0;
  RobustKernel kernel = RobustKernel::none;
  double kernel_scale = 0.1;  ///< m, width of the robust kernel
  int num_threads = 1;        ///< result does not depend on it
  /// > 0: the source's z axis is known to be the target's (a gravity-aligned scan) to this
  /// standard deviation (rad). The tilt of R e_z becomes two residuals weighed against the
  /// point residuals by their RMS (floored at 1 cm), and `information` includes them.
  double tilt_sigma = 0.0;
  InformationConfig information;
};

struct IcpResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  bool converged = false;    ///< the relative criterion was met before max_iterations
  int iterations = 0;        ///< Gauss-Newton steps taken
  double inlier_rmse = 0.0;  ///< m, RMS nearest-neighbour distance over inliers (Baek Eq. 19)
  double fitness = 0.0;      ///< inliers / source points
  std::size_t num_inliers = 0;
  /// J^T J of the final point-to-plane residuals (point-to-point residuals when the target
  /// has no normals), unweighted.
  Information information;
};

/// Refines T_target_source from `T_init`. `target_normals` is either empty or one unit normal
/// per target point; point_to_plane needs them. A target point whose normal is NaN (none
/// could be estimated) is no correspondence. Throws std::invalid_argument on bad input
/// (empty source, non-finite points, normals of the wrong size, bad config).
IcpResult align_icp(const Points& source, const PointIndex& target, const Normals& target_normals,
                    const Eigen::Isometry3d& T_init, const IcpConfig& config = {});

}  // namespace adit::registration
