#pragma once
// The 6x6 information matrix of a registration and what it says about degeneracy.
//
// Parameter order everywhere in Adit's registration: x, y, z, roll, pitch, yaw =
// translation of the source frame's origin in target axes (m), then small rotations
// about the target's x, y, z axes through the source origin (rad). A pose update is
// T_target_source <- [exp(dtheta) R, t + dt] (left perturbation about the source origin),
// so covariances are in the order and units DESIGN.md asks for: m^2 and rad^2.
//
// Normalisation (for degeneracy, independent of units, point count and where the source
// frame's origin happens to be): the raw H is re-expressed with rotations about the centroid
// c of the residual points, H_c = M^T H M with M = [[I, [c - o]x], [0, I]], then
//   N = S^T H_c S / n,   S = blockdiag(I3, G^-1/2),   G = tr(C) I3 - C,
// n the residual count, C the covariance of the residual points (m^2), so G^1/2 holds the
// RMS lever arms about the centroid: a rotation counts as the metres it moves a typical
// point. Each diagonal entry of N is then at most 1 for point-to-plane residuals with unit
// normals (all eigenvalues lie in [0, 2]); an eigenvalue is the mean squared share of the
// normals (and lever arms) along that direction. In a straight featureless drift the
// along-axis eigenvalue is the residual of the normals' noise (~1e-3), at curves, niches
// and branches it is ~1e-2 or more.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

namespace adit::registration {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

enum class PoseAxis { x, y, z, roll, pitch, yaw };
std::string_view pose_axis_name(PoseAxis axis);

struct InformationConfig {
  /// A direction is weak when its normalised eigenvalue is below this (dimensionless:
  /// 0.005 = normals tilted on average ~4 deg toward that direction).
  double weak_eigenvalue = 0.005;
};

struct Information {
  Matrix6d matrix = Matrix6d::Zero();      ///< raw sum of J^T J (translation rows 1, rotation m^2)
  Matrix6d normalized = Matrix6d::Zero();  ///< N above, dimensionless
  std::size_t residuals = 0;               ///< n, number of residuals summed
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();   ///< c - o, m, target axes
  Eigen::Matrix3d lever = Eigen::Matrix3d::Identity();  ///< G^1/2, m
  Vector6d eigenvalues = Vector6d::Zero();              ///< of `normalized`, ascending
  /// Columns, unit, in normalised coordinates: translation of the centroid (m), then
  /// rotation times lever arm (m).
  Matrix6d eigenvectors = Matrix6d::Zero();
  std::vector<int> weak_directions;  ///< eigen indices with value < weak_eigenvalue

  /// Ratio of the second-smallest to the smallest eigenvalue (inf when the smallest is 0).
  double weakest_margin() const;
  /// The axis that dominates eigenvector `i` (largest absolute component).
  PoseAxis dominant_axis(int i) const;
  /// sigma^2 H^-1 (m^2, rad^2) in the pose parametrisation (about the source origin),
  /// sigma in m (e.g. the inlier RMSE); eigenvalues of H are floored at 1e-12 of the
  /// largest, so unconstrained directions get huge finite variances.
  Matrix6d covariance(double sigma) const;
};

/// Builds the normalised form and its eigen-decomposition from a raw information matrix H
/// (about the source origin o), the residual points' centroid relative to o (`centroid`,
/// m, target axes) and their covariance about it (`spread`, m^2). Throws
/// std::invalid_argument when an input is not finite.
Information make_information(const Matrix6d& H, std::size_t residuals,
                             const Eigen::Vector3d& centroid, const Eigen::Matrix3d& spread,
                             const InformationConfig& config = {});

}  // namespace adit::registration
