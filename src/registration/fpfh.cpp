#include "adit/registration/fpfh.hpp"

#include <pcl/features/pfh_tools.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "adit/registration/parallel.hpp"
#include "adit/registration/point_index.hpp"

namespace adit::registration {
namespace {

constexpr int kBins = kFpfhBins / 3;  // 11 per angle
constexpr int kChunk = 512;           // points per task

using Histogram = Eigen::Matrix<float, kFpfhBins, 1>;

bool usable_normal(const Eigen::Vector3f& n) {
  return n.allFinite() && std::abs(n.squaredNorm() - 1.f) < 2e-3f;
}

int bin(double unit) {  // unit in [0, 1] -> 0..kBins-1
  return std::clamp(static_cast<int>(std::floor(kBins * unit)), 0, kBins - 1);
}

// Simplified point feature histogram of point i over its neighbours (i among them), the
// bins and normalisation of PCL's FPFHEstimation::computePointSPFHSignature.
Histogram spfh(const Points& p, const Normals& n, int i, const std::vector<Neighbor>& nbs) {
  Histogram h = Histogram::Zero();
  if (nbs.size() < 2) return h;
  const float increment = 100.f / static_cast<float>(nbs.size() - 1);
  const float inv_two_pi = 1.0f / (2.0f * static_cast<float>(M_PI));
  const Eigen::Vector4f pi(p[i].x(), p[i].y(), p[i].z(), 1.f);
  const Eigen::Vector4f ni(n[i].x(), n[i].y(), n[i].z(), 0.f);
  for (const Neighbor& nb : nbs) {
    if (nb.index == i) continue;
    const auto j = static_cast<std::size_t>(nb.index);
    const Eigen::Vector4f pj(p[j].x(), p[j].y(), p[j].z(), 1.f);
    const Eigen::Vector4f nj(n[j].x(), n[j].y(), n[j].z(), 0.f);
    float f1, f2, f3, f4;
    if (!pcl::computePairFeatures(pi, ni, pj, nj, f1, f2, f3, f4)) continue;
    h[bin((f1 + M_PI) * inv_two_pi)] += increment;
    h[kBins + bin((f2 + 1.0) * 0.5)] += increment;
    h[2 * kBins + bin((f3 + 1.0) * 0.5)] += increment;
  }
  return h;
}

// The neighbours' SPFH weighted by 1 / squared distance, each angle's histogram scaled to
// sum 100 (PCL's FPFHEstimation::weightPointSPFHSignature; the point itself is skipped).
Histogram weighted(const std::vector<Histogram>& spfhs, const std::vector<Neighbor>& nbs) {
  Histogram h = Histogram::Zero();
  double sum[3] = {0, 0, 0};
  for (const Neighbor& nb : nbs) {
    if (nb.squared_distance == 0.f) continue;
    const float w = 1.0f / nb.squared_distance;
    const Histogram& s = spfhs[static_cast<std::size_t>(nb.index)];
    for (int b = 0; b < kFpfhBins; ++b) {
      const float v = s[b] * w;
      sum[b / kBins] += v;
      h[b] += v;
    }
  }
  for (int a = 0; a < 3; ++a) {
    const double scale = sum[a] != 0 ? 100.0 / sum[a] : 0.0;
    for (int b = a * kBins; b < (a + 1) * kBins; ++b) h[b] = static_cast<float>(h[b] * scale);
  }
  return h;
}

void validate(const Points& points, const Normals& normals, const FpfhConfig& config) {
  if (points.size() != normals.size()) {
    throw std::invalid_argument("compute_fpfh: " + std::to_string(points.size()) + " points but " +
                                std::to_string(normals.size()) + " normals");
  }
  if (!(config.radius > 0.f) || config.max_neighbors < 2 || config.num_threads < 1) {
    throw std::invalid_argument("compute_fpfh: need radius > 0, max_neighbors >= 2, threads >= 1");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument("compute_fpfh: point " + std::to_string(i) + " is not finite");
    }
  }
}

}  // namespace

FpfhResult compute_fpfh(const Points& points, const Normals& normals, const FpfhConfig& config) {
  validate(points, normals, config);
  FpfhResult result;
  result.features = Features::Zero(kFpfhBins, static_cast<Eigen::Index>(points.size()));
  result.valid.assign(points.size(), 0);

  // Only points with usable normals take part (a NaN normal would poison the bin index).
  std::vector<int> used;
  used.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (usable_normal(normals[i])) used.push_back(static_cast<int>(i));
  if (used.empty()) {
    result.num_invalid = static_cast<int>(points.size());
    return result;
  }
  Points p(used.size());
  Normals n(used.size());
  for (std::size_t j = 0; j < used.size(); ++j) {
    p[j] = points[static_cast<std::size_t>(used[j])];
    n[j] = normals[static_cast<std::size_t>(used[j])];
  }

  const PointIndex index(p);
  const int count = static_cast<int>(p.size());
  const int chunks = (count + kChunk - 1) / kChunk;
  const bool cache =
      p.size() * static_cast<std::size_t>(config.max_neighbors) <= config.max_cached_neighbors;
  std::vector<std::vector<Neighbor>> cached(cache ? p.size() : 0);
  auto neighbors = [&](int i, std::vector<Neighbor>& out) {
    index.radius(p[static_cast<std::size_t>(i)], config.radius, out, config.max_neighbors);
  };

  std::vector<Histogram> spfhs(p.size());
  detail::parallel_chunks(chunks, config.num_threads, [&](int c) {
    std::vector<Neighbor> nbs;
    for (int i = c * kChunk; i < std::min(count, (c + 1) * kChunk); ++i) {
      std::vector<Neighbor>& list = cache ? cached[static_cast<std::size_t>(i)] : nbs;
      neighbors(i, list);
      spfhs[static_cast<std::size_t>(i)] = spfh(p, n, i, list);
    }
  });
  detail::parallel_chunks(chunks, config.num_threads, [&](int c) {
    std::vector<Neighbor> nbs;
    for (int i = c * kChunk; i < std::min(count, (c + 1) * kChunk); ++i) {
      if (!cache) neighbors(i, nbs);
      const Histogram h = weighted(spfhs, cache ? cached[static_cast<std::size_t>(i)] : nbs);
      // A point alone in its ball yields zeros: invalid.
      if (!h.allFinite() || !(h.sum() > 0.f)) continue;
      const auto col = static_cast<std::size_t>(used[static_cast<std::size_t>(i)]);
      result.features.col(static_cast<Eigen::Index>(col)) = h;
      result.valid[col] = 1;
    }
  });
  result.num_invalid = static_cast<int>(std::count(result.valid.begin(), result.valid.end(), 0));
  return result;
}

}  // namespace adit::registration
