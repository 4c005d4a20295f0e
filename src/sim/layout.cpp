#include "adit/sim/layout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace adit::sim {

const char* section_type_name(SectionType type) {
  switch (type) {
    case SectionType::regular_drift:
      return "regular_drift";
    case SectionType::irregular_ceiling:
      return "irregular_ceiling";
    case SectionType::curved_drift:
      return "curved_drift";
    case SectionType::intersection:
      return "intersection";
    case SectionType::railing_sump:
      return "railing_sump";
    case SectionType::straight_featureless:
      return "straight_featureless";
    case SectionType::twin_drifts:
      return "twin_drifts";
    case SectionType::ramp:
      return "ramp";
    case SectionType::niche:
      return "niche";
  }
  return "unknown";
}

double DriftProfile::roof_at(double u) const {
  const double half = 0.5 * width_m;
  const double x = std::clamp(u / half, -1.0, 1.0);
  return wall_height_m + (height_m - wall_height_m) * std::sqrt(std::max(0.0, 1.0 - x * x));
}

double Drift::length() const {
  return path_length(centerline);
}

namespace {
Eigen::Vector3d heading_of(const std::vector<Eigen::Vector3d>& path) {
  if (path.size() < 2) return Eigen::Vector3d::UnitX();
  Eigen::Vector3d d = path.back() - path[path.size() - 2];
  d.z() = 0.0;
  if (d.norm() < 1e-9) return Eigen::Vector3d::UnitX();
  return d.normalized();
}
}  // namespace

void append_line(std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& to, double step) {
  if (path.empty()) {
    path.push_back(to);
    return;
  }
  const Eigen::Vector3d from = path.back();
  const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / step)));
  for (int i = 1; i <= n; ++i) path.push_back(from + (to - from) * (double(i) / n));
}

void append_arc(std::vector<Eigen::Vector3d>& path, double radius, double angle_rad, double grade,
                double step) {
  if (path.empty()) throw std::invalid_argument("append_arc: the path needs a start point");
  const Eigen::Vector3d h = heading_of(path);
  const Eigen::Vector3d left(-h.y(), h.x(), 0.0);
  const double sign = angle_rad >= 0 ? 1.0 : -1.0;
  const Eigen::Vector3d start = path.back();
  const Eigen::Vector3d centre = start + sign * radius * left;
  const double arc = radius * std::abs(angle_rad);
  const int n = std::max(1, static_cast<int>(std::ceil(arc / step)));
  for (int i = 1; i <= n; ++i) {
    const double a = angle_rad * i / n;
    const Eigen::Vector3d r0 = start - centre;
    const double c = std::cos(a), s = std::sin(a);
    Eigen::Vector3d p =
        centre + Eigen::Vector3d(c * r0.x() - s * r0.y(), s * r0.x() + c * r0.y(), 0);
    p.z() = start.z() + grade * arc * i / n;
    path.push_back(p);
  }
}

void append_straight(std::vector<Eigen::Vector3d>& path, double length, double grade, double step) {
  if (path.empty()) throw std::invalid_argument("append_straight: the path needs a start point");
  const Eigen::Vector3d h = heading_of(path);
  append_line(path, path.back() + h * length + Eigen::Vector3d(0, 0, grade * length), step);
}

double path_length(const std::vector<Eigen::Vector3d>& path) {
  double s = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) s += (path[i] - path[i - 1]).norm();
  return s;
}

PathPoint point_at(const std::vector<Eigen::Vector3d>& path, double s) {
  if (path.size() < 2) throw std::invalid_argument("point_at: a path needs two points");
  double acc = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d d = path[i] - path[i - 1];
    const double len = d.norm();
    if (len <= 0.0) continue;
    if (s <= acc + len || i + 1 == path.size()) {
      const double t = std::clamp((s - acc) / len, 0.0, 1.0);
      return {path[i - 1] + t * d, d / len};
    }
    acc += len;
  }
  return {path.back(), (path.back() - path[path.size() - 2]).normalized()};
}

double project_onto(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity(), best_s = 0.0, acc = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d d = path[i] - path[i - 1];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - path[i - 1]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (path[i - 1] + t * d - p).squaredNorm();
    if (dist < best) {
      best = dist;
      best_s = acc + t * std::sqrt(len2);
    }
    acc += std::sqrt(len2);
  }
  return best_s;
}

}  // namespace adit::sim

namespace adit::sim {

Drift make_branch(const MineLayout& layout, int parent, double at_m, double turn_rad,
                  double length_m, const std::string& name) {
  if (parent < 0 || parent >= static_cast<int>(layout.drifts.size()))
    throw std::invalid_argument("make_branch: no parent drift " + std::to_string(parent));
  const Drift& p = layout.drifts[parent];
  const PathPoint at = point_at(p.centerline, at_m);
  Eigen::Vector3d h(at.tangent.x(), at.tangent.y(), 0);
  h.normalize();
  const Eigen::Vector3d dir(std::cos(turn_rad) * h.x() - std::sin(turn_rad) * h.y(),
                            std::sin(turn_rad) * h.x() + std::cos(turn_rad) * h.y(), 0);
  Drift d;
  d.name = name;
  d.parent = parent;
  d.profile = p.profile;
  d.centerline = {at.position};
  append_line(d.centerline, at.position + dir * length_m);
  return d;
}

}  // namespace adit::sim
