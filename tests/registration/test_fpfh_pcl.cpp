// compute_fpfh against PCL's own FPFHEstimationOMP (the implementation it replaced, and the
// one Open3D-style pipelines use): the same descriptors, so map packages built before the
// change still match queries described after it. Kept apart from test_fpfh.cpp because
// PCL's feature headers cost ~40 s to compile.
#include <gtest/gtest.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <random>

#include "adit/registration/fpfh.hpp"
#include "adit/registration/normals.hpp"

namespace reg = adit::registration;

namespace {

// A drift-like tube of radius 2 m with a bumpy wall and a niche, at a 0.5 m spacing with
// jitter: a map voxel cloud in miniature.
reg::Points tube(std::mt19937& rng) {
  std::uniform_real_distribution<float> jitter(-0.1f, 0.1f);
  reg::Points points;
  for (float x = 0.f; x < 20.f; x += 0.5f) {
    for (float a = 0.f; a < 2 * static_cast<float>(M_PI); a += 0.25f) {
      const float r =
          2.f + 0.3f * std::sin(1.3f * x) * std::cos(3 * a) + (x > 12 && a < 1 ? 1.f : 0.f);
      points.emplace_back(x + jitter(rng), r * std::cos(a) + jitter(rng),
                          r * std::sin(a) + jitter(rng));
    }
  }
  return points;
}

// The histograms PCL computes with the same neighbourhoods (the `max_neighbors` nearest
// within the radius).
reg::Features pcl_fpfh(const reg::Points& points, const reg::Normals& normals,
                       const reg::FpfhConfig& config) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto nrm = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    cloud->push_back({points[i].x(), points[i].y(), points[i].z()});
    pcl::Normal n;
    n.getNormalVector3fMap() = normals[i];
    nrm->push_back(n);
  }
  struct Capped : pcl::search::KdTree<pcl::PointXYZ> {
    unsigned cap;
    explicit Capped(unsigned c) : pcl::search::KdTree<pcl::PointXYZ>(true), cap(c) {}
    using pcl::search::KdTree<pcl::PointXYZ>::radiusSearch;
    int radiusSearch(const pcl::PointXYZ& p, double r, pcl::Indices& k, std::vector<float>& d,
                     unsigned int max_nn) const override {
      return pcl::search::KdTree<pcl::PointXYZ>::radiusSearch(p, r, k, d,
                                                              max_nn == 0 ? cap : max_nn);
    }
  };
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> est;
  est.setInputCloud(cloud);
  est.setInputNormals(nrm);
  est.setSearchMethod(std::make_shared<Capped>(static_cast<unsigned>(config.max_neighbors)));
  est.setRadiusSearch(config.radius);
  est.setNumberOfThreads(1);
  pcl::PointCloud<pcl::FPFHSignature33> out;
  est.compute(out);
  reg::Features f(reg::kFpfhBins, static_cast<Eigen::Index>(out.size()));
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int b = 0; b < reg::kFpfhBins; ++b)
      f(b, static_cast<Eigen::Index>(i)) = out[i].histogram[b];
  return f;
}

}  // namespace

TEST(FpfhPcl, DescriptorsEqualPclsFpfhEstimation) {
  std::mt19937 rng(3);
  const reg::Points all = tube(rng);
  const auto est = reg::estimate_normals(all);
  reg::Points points;  // PCL has no notion of an invalid normal: leave those points out
  reg::Normals normals;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!est.valid[i]) continue;
    points.push_back(all[i]);
    normals.push_back(est.normals[i].dot(Eigen::Vector3f(10.f, 0.f, 0.f) - all[i]) < 0
                          ? Eigen::Vector3f(-est.normals[i])
                          : est.normals[i]);
  }
  ASSERT_GT(points.size(), 0.9 * all.size());
  for (const int cap : {100, 20}) {  // 20: most balls hold more, so the cap decides
    reg::FpfhConfig config;
    config.radius = 1.5f;
    config.max_neighbors = cap;
    config.max_cached_neighbors = cap == 20 ? 0 : config.max_cached_neighbors;  // both paths
    const auto ours = reg::compute_fpfh(points, normals, config);
    const reg::Features theirs = pcl_fpfh(points, normals, config);
    ASSERT_EQ(ours.features.cols(), theirs.cols());
    EXPECT_EQ(ours.num_invalid, 0);
    // Bins sum to 100 per angle: 1e-3 is float rounding of sums taken in another order.
    const float diff = (ours.features - theirs).cwiseAbs().maxCoeff();
    EXPECT_LT(diff, 1e-3f) << "cap " << cap;
    EXPECT_GT(theirs.cwiseAbs().maxCoeff(), 1.f);  // not comparing two zero matrices
  }
}
