#include "adit/registration/fpfh.hpp"

#include <pcl/features/fpfh_omp.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pcl_convert.hpp"

namespace adit::registration {
namespace {

// PCL's Feature asks its search for *all* neighbours within the radius (max_nn = 0);
// this tree keeps the `cap` nearest of them (FLANN's KNN-radius result set), sorted.
class CappedKdTree : public pcl::search::KdTree<pcl::PointXYZ> {
 public:
  explicit CappedKdTree(unsigned int cap) : pcl::search::KdTree<pcl::PointXYZ>(true), cap_(cap) {}
  using pcl::search::KdTree<pcl::PointXYZ>::radiusSearch;
  int radiusSearch(const pcl::PointXYZ& point, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn) const override {
    const unsigned int cap = max_nn == 0 ? cap_ : std::min(max_nn, cap_);
    return pcl::search::KdTree<pcl::PointXYZ>::radiusSearch(point, radius, k_indices,
                                                            k_sqr_distances, cap);
  }

 private:
  unsigned int cap_;
};

bool usable_normal(const Eigen::Vector3f& n) {
  return n.allFinite() && std::abs(n.squaredNorm() - 1.f) < 2e-3f;
}

}  // namespace

FpfhResult compute_fpfh(const Points& points, const Normals& normals, const FpfhConfig& config) {
  if (points.size() != normals.size()) {
    throw std::invalid_argument("compute_fpfh: " + std::to_string(points.size()) + " points but " +
                                std::to_string(normals.size()) + " normals");
  }
  if (!(config.radius > 0.f) || config.max_neighbors < 2 || config.threads < 1) {
    throw std::invalid_argument("compute_fpfh: need radius > 0, max_neighbors >= 2, threads >= 1");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument("compute_fpfh: point " + std::to_string(i) + " is not finite");
    }
  }

  FpfhResult result;
  result.features = Features::Zero(kFpfhBins, static_cast<Eigen::Index>(points.size()));
  result.valid.assign(points.size(), 0);

  // Only points with usable normals enter PCL (a NaN normal would poison the bin index).
  std::vector<int> used;
  used.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (usable_normal(normals[i])) used.push_back(static_cast<int>(i));
  }
  if (!used.empty()) {
    Points surface_points(used.size());
    Normals surface_normals(used.size());
    for (std::size_t j = 0; j < used.size(); ++j) {
      surface_points[j] = points[used[j]];
      surface_normals[j] = normals[used[j]];
    }
    pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> estimator;
    estimator.setInputCloud(detail::to_pcl(surface_points));
    estimator.setInputNormals(detail::to_pcl_normals(surface_normals));
    estimator.setSearchMethod(
        std::make_shared<CappedKdTree>(static_cast<unsigned int>(config.max_neighbors)));
    estimator.setRadiusSearch(config.radius);
    estimator.setNumberOfThreads(static_cast<unsigned int>(config.threads));
    pcl::PointCloud<pcl::FPFHSignature33> out;
    estimator.compute(out);
    if (out.size() != used.size()) {
      throw std::logic_error("compute_fpfh: PCL returned " + std::to_string(out.size()) +
                             " descriptors for " + std::to_string(used.size()) + " points");
    }
    for (std::size_t j = 0; j < used.size(); ++j) {
      const Eigen::Map<const Eigen::Matrix<float, kFpfhBins, 1>> h(out[j].histogram);
      // A point alone in its ball yields NaN (0/0 normalisation) or zeros: invalid.
      if (!h.allFinite() || !(h.sum() > 0.f)) continue;
      result.features.col(used[j]) = h;
      result.valid[used[j]] = 1;
    }
  }
  result.num_invalid = static_cast<int>(std::count(result.valid.begin(), result.valid.end(), 0));
  return result;
}

}  // namespace adit::registration
