#include "adit/registration/surface_stats.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "adit/registration/downsample.hpp"

namespace adit::registration {
namespace {

// The q-quantile (0..1) of `v` (reordered in place); 0 when empty.
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::vector<std::size_t> sample(std::size_t n, int max_samples) {
  const std::size_t want = max_samples > 0 ? std::min(n, static_cast<std::size_t>(max_samples)) : n;
  std::vector<std::size_t> out(want);
  const double step = static_cast<double>(n) / static_cast<double>(want);
  for (std::size_t k = 0; k < want; ++k) out[k] = static_cast<std::size_t>(k * step);
  return out;
}

// Distance of point i to the plane of its neighbours (i left out), if they form a surface.
std::optional<double> plane_residual(const PointIndex& index, std::size_t i,
                                     const std::vector<Neighbor>& nb, const SurfaceStatsConfig& c) {
  const Points& pts = index.points();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int count = 0;
  for (const auto& x : nb)
    if (x.index != static_cast<int>(i)) {
      mean += pts[static_cast<std::size_t>(x.index)].cast<double>();
      ++count;
    }
  if (count < c.min_neighbors) return std::nullopt;
  mean /= count;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : nb)
    if (x.index != static_cast<int>(i)) {
      const Eigen::Vector3d d = pts[static_cast<std::size_t>(x.index)].cast<double>() - mean;
      cov += d * d.transpose();
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d& ev = es.eigenvalues();  // ascending
  if (!(ev(2) > 0) || ev(1) < c.min_planarity * ev(2)) return std::nullopt;
  return std::abs(es.eigenvectors().col(0).dot(pts[i].cast<double>() - mean));
}

}  // namespace

SurfaceStats measure_surface(const PointIndex& index, const SurfaceStatsConfig& c) {
  SurfaceStats s;
  const Points& pts = index.points();
  if (pts.size() < 2) return s;
  const std::vector<std::size_t> picked = sample(pts.size(), c.max_samples);
  std::vector<double> spacing, residual;
  spacing.reserve(picked.size());
  std::vector<Neighbor> nb;
  for (const std::size_t i : picked) {
    index.knn(pts[i], 4, nb);  // exact duplicates are not neighbours
    for (const auto& x : nb)
      if (x.index != static_cast<int>(i) && x.squared_distance > 0.f) {
        spacing.push_back(std::sqrt(static_cast<double>(x.squared_distance)));
        break;
      }
  }
  s.samples = static_cast<int>(spacing.size());
  s.spacing_m = quantile(spacing, 0.5);
  s.spacing_p90_m = quantile(spacing, 0.9);
  s.radius_m = std::max(c.min_radius, c.radius_spacings * s.spacing_m);
  residual.reserve(picked.size());
  for (const std::size_t i : picked) {
    index.radius(pts[i], static_cast<float>(s.radius_m), nb, c.max_neighbors);
    if (const auto r = plane_residual(index, i, nb, c)) residual.push_back(*r);
  }
  s.noise_samples = static_cast<int>(residual.size());
  s.noise_m = 1.4826 * quantile(residual, 0.5);
  s.noise_p90_m = quantile(residual, 0.9);
  return s;
}

Points thinned(const Points& points, double cell) {
  if (cell <= 0) return points;
  DownsampleConfig dc;
  dc.voxel_size = static_cast<float>(cell);
  dc.isolated.enabled = false;
  return downsample(points, dc).points;
}

SurfaceStats measure_thinned(const Points& points, double cell, const SurfaceStatsConfig& c) {
  if (points.size() < 2) return {};
  Points t = thinned(points, cell);
  if (t.size() < 2) return {};
  return measure_surface(PointIndex(std::move(t)), c);
}

double core_sigma(const std::vector<float>& r, double window, double start) {
  if (r.size() < 10 || window <= 0 || start <= 0) return 0.0;
  const std::size_t step = std::max<std::size_t>(1, r.size() / 2000);
  double sigma = start, share = 0.5;
  for (int iter = 0; iter < 15; ++iter) {
    double w_sum = 0, w_r2 = 0, n = 0;
    for (std::size_t i = 0; i < r.size(); i += step, ++n) {
      const double x = r[i];
      if (x > window) continue;
      const double core =
          share * std::sqrt(2.0 / M_PI) / sigma * std::exp(-0.5 * x * x / (sigma * sigma));
      const double w = core / (core + (1.0 - share) / window);
      w_sum += w;
      w_r2 += w * x * x;
    }
    if (w_sum <= 0) return 0.0;
    share = std::clamp(w_sum / n, 0.01, 0.99);
    sigma = std::max(1e-4, std::sqrt(w_r2 / w_sum));
  }
  return sigma;
}

void measure_residual(const Points& fine, const PointIndex& coarse, const Normals& normals,
                      double max_distance, SurfaceStats& s, const SurfaceStatsConfig& c) {
  s.residual_samples = 0;
  s.residual_m = 0;
  if (fine.empty() || normals.size() != coarse.size()) return;
  std::vector<float> residual;
  std::vector<Neighbor> nb;
  for (const std::size_t i : sample(fine.size(), c.max_samples)) {
    coarse.knn(fine[i], 2, nb);  // the point itself may be one of the coarse points
    for (const auto& x : nb) {
      if (x.squared_distance <= 0.f) continue;
      if (x.squared_distance > max_distance * max_distance) break;
      const auto k = static_cast<std::size_t>(x.index);
      if (normals[k].allFinite())
        residual.push_back(std::abs(normals[k].dot(fine[i] - coarse.points()[k])));
      break;
    }
  }
  s.residual_samples = static_cast<int>(residual.size());
  s.residual_m = core_sigma(residual, c.residual_window, c.residual_window / 10);
}

double fit_sigma(const SurfaceStats& a, const SurfaceStats& b) {
  return std::sqrt(0.5 * (a.residual_m * a.residual_m + b.residual_m * b.residual_m));
}

}  // namespace adit::registration
