#include "adit/slam/floor_plane.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace adit::slam {

std::optional<FloorPlane> fit_floor_plane(const std::vector<Eigen::Vector3d>& points,
                                          const FloorPlaneConfig& c) {
  if (!(c.inlier_m > 0) || c.iterations < 1 || !(c.radius_m > 0))
    throw std::invalid_argument("floor plane: inlier distance, iterations, radius must be > 0");
  std::vector<Eigen::Vector3d> cand;
  for (const auto& p : points)
    if (p.z() < -c.below_m && p.head<2>().norm() < c.radius_m) cand.push_back(p);
  if (cand.size() < c.min_inliers) return std::nullopt;
  std::mt19937_64 rng(c.seed);
  std::uniform_int_distribution<std::size_t> pick(0, cand.size() - 1);
  const double cos_tilt = std::cos(c.max_tilt_rad);
  Eigen::Vector4d best(0, 0, 1, 0);
  std::size_t best_count = 0;
  for (int it = 0; it < c.iterations; ++it) {
    const Eigen::Vector3d& a = cand[pick(rng)];
    const Eigen::Vector3d& b = cand[pick(rng)];
    const Eigen::Vector3d& d = cand[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(d - a);
    if (n.norm() < 1e-6) continue;
    n.normalize();
    if (n.z() < 0) n = -n;
    if (n.z() < cos_tilt) continue;
    const double off = -n.dot(a);
    std::size_t count = 0;
    for (const auto& p : cand) count += std::abs(n.dot(p) + off) < c.inlier_m ? 1 : 0;
    if (count > best_count) {
      best_count = count;
      best << n, off;
    }
  }
  if (best_count < c.min_inliers ||
      static_cast<double>(best_count) < c.min_inlier_share * static_cast<double>(cand.size()))
    return std::nullopt;
  // Least squares over the inliers: the smallest principal direction.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<const Eigen::Vector3d*> in;
  for (const auto& p : cand)
    if (std::abs(best.head<3>().dot(p) + best[3]) < c.inlier_m) {
      in.push_back(&p);
      mean += p;
    }
  mean /= static_cast<double>(in.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto* p : in) cov += (*p - mean) * (*p - mean).transpose();
  Eigen::Vector3d n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  if (n.z() < 0) n = -n;
  FloorPlane f;
  f.plane << n, -n.dot(mean);
  f.inliers = in.size();
  double ss = 0;
  for (const auto* p : in) ss += std::pow(n.dot(*p) + f.plane[3], 2);
  f.rmse = std::sqrt(ss / static_cast<double>(in.size()));
  return f;
}

Eigen::Vector4d transform_plane(const Eigen::Isometry3d& T_A_B, const Eigen::Vector4d& plane) {
  const Eigen::Vector3d n = T_A_B.rotation() * plane.head<3>();
  Eigen::Vector4d out;
  out << n, plane[3] - n.dot(T_A_B.translation());
  return out;
}

bool same_floor(const Eigen::Isometry3d& Ta, const Eigen::Vector4d& pa, const Eigen::Isometry3d& Tb,
                const Eigen::Vector4d& pb, const SameFloorConfig& c) {
  const Eigen::Vector4d wa = transform_plane(Ta, pa);
  const Eigen::Vector4d wb = transform_plane(Tb, pb);
  const double cosang = std::clamp(wa.head<3>().dot(wb.head<3>()), -1.0, 1.0);
  if (std::acos(cosang) > c.max_angle_rad) return false;
  const Eigen::Vector3d foot_a = Ta * (pa.head<3>() * -pa[3]);
  const Eigen::Vector3d foot_b = Tb * (pb.head<3>() * -pb[3]);
  return std::abs(wb.head<3>().dot(foot_a) + wb[3]) < c.max_offset_m &&
         std::abs(wa.head<3>().dot(foot_b) + wa[3]) < c.max_offset_m;
}

std::vector<FloorConstraint> floor_constraints(
    const std::vector<Eigen::Isometry3d>& T, const std::vector<std::optional<Eigen::Vector4d>>& pl,
    std::size_t window, const SameFloorConfig& c) {
  if (T.size() != pl.size())
    throw std::invalid_argument("floor constraints: one plane (or none) per node needed");
  std::vector<FloorConstraint> out;
  for (std::size_t i = 0; i < T.size(); ++i) {
    if (!pl[i]) continue;
    for (std::size_t j = i + 1; j < T.size() && j <= i + window; ++j) {
      if (!pl[j] || !pl[j - 1] || !same_floor(T[j - 1], *pl[j - 1], T[j], *pl[j], c)) break;
      if (same_floor(T[i], *pl[i], T[j], *pl[j], c)) out.push_back({i, j, *pl[i], *pl[j]});
    }
  }
  return out;
}

}  // namespace adit::slam
