#pragma once
// Scan-to-local-map registration: point-to-plane Gauss-Newton with a Geman-McClure robust
// kernel, in the parametrisation of adit/registration/information.hpp, with a motion prior
// held in the directions the geometry does not constrain.
//
// Degeneracy: at the predicted pose, the normalised information (make_information) says
// which directions are weak (eigenvalue < information.weak_eigenvalue). In those directions
// a prior term ties the pose to the prediction (weight `prior_weight` x the residual count,
// in normalised units, so the data's own weak information, ~1e-3 per residual, cannot drag
// it); strong directions are left to the data alone.

#include <Eigen/Geometry>
#include <vector>

#include "adit/registration/information.hpp"
#include "adit/slam/local_map.hpp"

namespace adit::slam {

struct FrameRegistrationConfig {
  int max_iterations = 30;
  double convergence_m = 1e-3;    ///< stop when the step moves a point at 10 m less than this
  int num_threads = 2;            ///< 1 or 2; the result does not depend on it
  double kernel_ratio = 1.0 / 3;  ///< robust kernel scale = ratio x correspondence threshold
  double prior_weight = 1.0;      ///< prior weight per residual in weak directions (normalised)
  bool hold_weak_directions = true;
  registration::InformationConfig information;  ///< weak_eigenvalue threshold
};

struct FrameRegistration {
  Eigen::Isometry3d T_odom_sensor = Eigen::Isometry3d::Identity();
  bool converged = false;
  int iterations = 0;
  std::size_t inliers = 0;
  double rmse = 0;  ///< m, point-to-plane, inliers
  /// Of the final correspondences, unweighted, about the sensor origin.
  registration::Information information;
  /// Eigen indices of `information` at the prediction that were held (weak directions).
  std::vector<int> held;
  registration::Information information_at_prediction;
};

/// Registers `source` (sensor frame, deskewed) to `map`, starting at (and holding weak
/// directions to) `T_pred`. `max_distance` is the correspondence threshold (m).
FrameRegistration register_frame(const std::vector<Eigen::Vector3d>& source, const LocalMap& map,
                                 const Eigen::Isometry3d& T_pred, double max_distance,
                                 const FrameRegistrationConfig& config = {});

/// The rows P (one per held direction, raw pose parametrisation) whose P * delta measure a
/// pose change along the weak eigenvectors of `info`.
Eigen::Matrix<double, Eigen::Dynamic, 6> weak_rows(const registration::Information& info,
                                                   const std::vector<int>& directions);

/// Translation covariance (m^2) of a registration, sigma^2 (H)^-1 with the weak directions
/// given `weak_variance` (m^2) instead.
Eigen::Matrix3d translation_covariance(const registration::Information& info, double sigma,
                                       const std::vector<int>& weak, double weak_variance);

/// Unit translation parts of the weak eigenvectors `weak` of `info` (odometry frame); a weak
/// direction that is a pure rotation has none.
std::vector<Eigen::Vector3d> weak_translations(const registration::Information& info,
                                               const std::vector<int>& weak);

}  // namespace adit::slam
