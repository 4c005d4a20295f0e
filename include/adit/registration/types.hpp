#pragma once
// Types shared by the registration stages. Every stage works on points in one local
// metric frame (a cloud's float offsets from its origin); absolute coordinates stay
// in adit::PointCloud::origin.

#include <Eigen/Core>
#include <vector>

namespace adit::registration {

using Points = std::vector<Eigen::Vector3f>;
using Normals = std::vector<Eigen::Vector3f>;  ///< unit length, oriented toward the sensor

inline constexpr int kFpfhBins = 33;
/// FPFH descriptors, one column per point (column-major: each descriptor is contiguous).
using Features = Eigen::Matrix<float, kFpfhBins, Eigen::Dynamic>;

/// A putative match: source point `source` corresponds to target point `target`.
struct Correspondence {
  int source = 0;
  int target = 0;
  float feature_distance = 0.f;  ///< squared L2 distance in feature space
};
using Correspondences = std::vector<Correspondence>;

}  // namespace adit::registration
