#pragma once
// Start poses for the turn probe: a fit about to be called unique is refined again from its
// pose turned both ways about each of the scan's axes through the scan's centroid. A short
// scan's fit can rest in a basin tilted off a better one nearby that no search proposed.

#include <Eigen/Geometry>
#include <vector>

namespace adit::localize {

/// For each reach d (m) and each scan axis, `T_map_scan` turned by +-d / radius (rad) about
/// the axis through `centroid` (scan frame): the scan's points at `radius` from the centroid
/// move by d. None when radius is not positive.
std::vector<Eigen::Isometry3d> turn_starts(const Eigen::Isometry3d& T_map_scan,
                                           const Eigen::Vector3d& centroid, double radius,
                                           const std::vector<double>& reach_m);

}  // namespace adit::localize
