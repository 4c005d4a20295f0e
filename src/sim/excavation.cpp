#include "excavation.hpp"

#include <cmath>

#include "route.hpp"

namespace adit::sim {
namespace {

Eigen::Vector3d horizontal(const Eigen::Vector3d& v) {
  const Eigen::Vector3d h(v.x(), v.y(), 0.0);
  return h.norm() > 1e-9 ? Eigen::Vector3d(h.normalized()) : Eigen::Vector3d::UnitX();
}

// A drift whose start lies on `d`'s centerline past arc length `s` branches off there.
bool branch_beyond(const MineLayout& layout, int d, double s) {
  for (const Drift& other : layout.drifts) {
    if (other.parent != d || other.centerline.empty()) continue;
    const auto& cl = layout.drifts[d].centerline;
    if (project_onto(cl, other.centerline.front()) > s - 6.0) return true;
  }
  return false;
}

}  // namespace

std::vector<ExcavatedHeading> plan_excavation(const MineLayout& layout, double advance_m) {
  std::vector<ExcavatedHeading> out;
  if (!(advance_m > 0)) return out;
  for (std::size_t i = 0; i < layout.drifts.size(); ++i) {
    const Drift& d = layout.drifts[i];
    if (!d.in_map || !d.cap_end || d.type == SectionType::niche || d.infra.door) continue;
    const double length = d.length();
    if (length < advance_m + 15.0) continue;
    const double cut = length - advance_m;
    if (branch_beyond(layout, static_cast<int>(i), cut)) continue;
    const PathPoint at = point_at(d.centerline, cut);
    out.push_back({static_cast<int>(i), cut, advance_m, at.position, horizontal(at.tangent)});
  }
  return out;
}

bool excavated_after_map(const MineLayout& layout, const std::vector<ExcavatedHeading>& headings,
                         const Eigen::Vector3d& p) {
  for (const ExcavatedHeading& h : headings) {
    if ((p - h.face).dot(h.axis) <= 0.0) continue;
    const Drift& d = layout.drifts[h.drift];
    const double s = project_onto(d.centerline, p);
    if (s < h.cut_m - 1.0) continue;
    const Eigen::Vector3d c = point_at(d.centerline, s).position;
    const Eigen::Vector3d r = p - c;
    const double lateral = std::hypot(r.x(), r.y());
    if (lateral < 0.5 * d.profile.width_m + 2.0 && r.z() > -1.5 && r.z() < d.profile.height_m + 2.5)
      return true;
  }
  return false;
}

std::vector<Eigen::Vector3d> old_face_points(const MineLayout& layout,
                                             const std::vector<ExcavatedHeading>& headings,
                                             double spacing, Random& rng) {
  std::vector<Eigen::Vector3d> out;
  for (const ExcavatedHeading& h : headings) {
    const DriftProfile& prof = layout.drifts[h.drift].profile;
    const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(h.axis).normalized();
    const double half = 0.5 * prof.width_m;
    for (double u = -half; u <= half; u += spacing)
      for (double z = 0.0; z <= prof.roof_at(u); z += spacing)
        out.push_back(h.face + u * lateral + z * Eigen::Vector3d::UnitZ() +
                      rng.normal(0.0, 0.12) * h.axis);
  }
  return out;
}

std::vector<Zone> excavation_zones(const MineLayout& layout,
                                   const std::vector<ExcavatedHeading>& headings) {
  std::vector<Zone> out;
  for (const ExcavatedHeading& h : headings) {
    const Drift& d = layout.drifts[h.drift];
    out.push_back({h.drift, std::max(2.0, h.cut_m - 15.0), usable_end(d, 2.0), d.type});
  }
  return out;
}

}  // namespace adit::sim
