#include "adit/registration/normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "adit/registration/parallel.hpp"
#include "adit/registration/point_index.hpp"

namespace adit::registration {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr int kChunk = 1024;  // points per task

void require_finite(const Points& points, const char* what) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument(std::string(what) + ": point " + std::to_string(i) +
                                  " is not finite");
    }
  }
}

void require_same_size(const Points& points, const Normals& normals, const char* what) {
  if (points.size() != normals.size()) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(points.size()) +
                                " points but " + std::to_string(normals.size()) + " normals");
  }
}

// Flip n so that n . (target - p) >= 0; NaN normals stay NaN.
Eigen::Vector3f facing(const Eigen::Vector3f& n, const Eigen::Vector3f& p,
                       const Eigen::Vector3f& target) {
  return n.dot(target - p) < 0.f ? Eigen::Vector3f(-n) : n;
}

}  // namespace

NormalEstimate estimate_normals(const Points& points, const NormalConfig& config) {
  if (!(config.radius > 0.f) || config.max_neighbors < 3 || config.min_neighbors < 3 ||
      config.min_neighbors > config.max_neighbors || config.num_threads < 1) {
    throw std::invalid_argument(
        "estimate_normals: need radius > 0, 3 <= min_neighbors <= max_neighbors, threads >= 1");
  }
  require_finite(points, "estimate_normals");
  NormalEstimate out;
  out.normals.assign(points.size(), Eigen::Vector3f::Constant(kNaN));
  out.curvature.assign(points.size(), kNaN);
  out.valid.assign(points.size(), 0);
  if (points.empty()) return out;

  const PointIndex index(points);
  const int n = static_cast<int>(points.size());
  detail::parallel_chunks((n + kChunk - 1) / kChunk, config.num_threads, [&](int chunk) {
    std::vector<Neighbor> neighbors;
    for (int i = chunk * kChunk; i < std::min(n, (chunk + 1) * kChunk); ++i) {
      index.radius(points[i], config.radius, neighbors, config.max_neighbors);
      if (static_cast<int>(neighbors.size()) < config.min_neighbors) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& nb : neighbors) mean += points[nb.index].cast<double>();
      mean /= static_cast<double>(neighbors.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const auto& nb : neighbors) {
        const Eigen::Vector3d d = points[nb.index].cast<double>() - mean;
        cov.noalias() += d * d.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
      // (Nearly) collinear or coincident neighbours: the plane is undetermined.
      if (!(lambda[1] > 1e-8 * lambda[2]) || !(lambda[2] > 0.0)) continue;
      out.normals[i] = eig.eigenvectors().col(0).normalized().cast<float>();
      out.curvature[i] = static_cast<float>(lambda[0] / lambda.sum());
      out.valid[i] = 1;
    }
  });
  out.num_invalid = static_cast<int>(std::count(out.valid.begin(), out.valid.end(), 0));
  return out;
}

Normals orient_toward_point(const Points& points, const Normals& normals,
                            const Eigen::Vector3f& viewpoint) {
  require_same_size(points, normals, "orient_toward_point");
  if (!viewpoint.allFinite())
    throw std::invalid_argument("orient_toward_point: viewpoint not finite");
  Normals out(normals.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = facing(normals[i], points[i], viewpoint);
  return out;
}

Normals orient_toward_viewpoints(const Points& points, const Normals& normals,
                                 const Viewpoints& viewpoints) {
  require_same_size(points, normals, "orient_toward_viewpoints");
  const auto& positions = viewpoints.positions;
  if (positions.empty()) throw std::invalid_argument("orient_toward_viewpoints: no viewpoints");
  require_finite(positions, "orient_toward_viewpoints: viewpoint");
  Normals out(normals.size());
  if (!viewpoints.point_viewpoint.empty()) {
    if (viewpoints.point_viewpoint.size() != points.size()) {
      throw std::invalid_argument("orient_toward_viewpoints: point_viewpoint has " +
                                  std::to_string(viewpoints.point_viewpoint.size()) +
                                  " entries for " + std::to_string(points.size()) + " points");
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      const int v = viewpoints.point_viewpoint[i];
      if (v < 0 || v >= static_cast<int>(positions.size())) {
        throw std::invalid_argument("orient_toward_viewpoints: point " + std::to_string(i) +
                                    " has viewpoint index " + std::to_string(v) + " outside [0, " +
                                    std::to_string(positions.size()) + ")");
      }
      out[i] = facing(normals[i], points[i], positions[v]);
    }
    return out;
  }
  const PointIndex index(positions);
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i] = facing(normals[i], points[i], positions[index.nearest(points[i]).index]);
  }
  return out;
}

Normals orient_toward_interior(const Points& points, const Normals& normals,
                               const InteriorConfig& config) {
  require_same_size(points, normals, "orient_toward_interior");
  if (!(config.radius > 0.f) || !(config.cell_size > 0.f)) {
    throw std::invalid_argument("orient_toward_interior: radius and cell_size must be > 0");
  }
  require_finite(points, "orient_toward_interior");
  Normals out = normals;
  if (points.empty()) return out;

  // Group points by cube: (key, index) sorted by key.
  std::vector<std::pair<Eigen::Vector3i, int>> cells(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    cells[i] = {(points[i] / config.cell_size).array().floor().cast<int>(), static_cast<int>(i)};
  }
  const auto less = [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(cells.begin(), cells.end(), [&](const auto& a, const auto& b) {
    return less(a.first, b.first) || (a.first == b.first && a.second < b.second);
  });

  const PointIndex index(points);
  std::vector<Neighbor> ball;
  for (std::size_t begin = 0; begin < cells.size();) {
    std::size_t end = begin;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    while (end < cells.size() && cells[end].first == cells[begin].first) {
      centroid += points[cells[end].second].cast<double>();
      ++end;
    }
    centroid /= static_cast<double>(end - begin);
    index.radius(centroid.cast<float>(), config.radius, ball);
    Eigen::Vector3d interior = Eigen::Vector3d::Zero();
    for (const auto& nb : ball) interior += points[nb.index].cast<double>();
    if (!ball.empty())
      interior /= static_cast<double>(ball.size());
    else
      interior = centroid;
    for (std::size_t k = begin; k < end; ++k) {
      const int i = cells[k].second;
      out[i] = facing(normals[i], points[i], interior.cast<float>());
    }
    begin = end;
  }
  return out;
}

}  // namespace adit::registration
