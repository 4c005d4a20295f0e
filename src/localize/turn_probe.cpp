#include "adit/localize/turn_probe.hpp"

namespace adit::localize {

std::vector<Eigen::Isometry3d> turn_starts(const Eigen::Isometry3d& T_map_scan,
                                           const Eigen::Vector3d& centroid, double radius,
                                           const std::vector<double>& reach_m) {
  std::vector<Eigen::Isometry3d> out;
  if (!(radius > 0)) return out;
  const Eigen::Vector3d c = T_map_scan * centroid;
  for (int axis = 0; axis < 3; ++axis)
    for (double d : reach_m)
      for (double sign : {1.0, -1.0}) {
        Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
        R.linear() =
            Eigen::AngleAxisd(sign * d / radius, T_map_scan.linear().col(axis)).toRotationMatrix();
        R.translation() = c - R.linear() * c;
        out.push_back(R * T_map_scan);
      }
  return out;
}

}  // namespace adit::localize
