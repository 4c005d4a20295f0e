#include <algorithm>
#include <cmath>

#include "adit/sim/scenario.hpp"
#include "route.hpp"

namespace adit::sim {

std::vector<Eigen::Vector3d> sub_path(const Drift& d, double a, double b) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(b - a))));
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i <= n; ++i) out.push_back(point_at(d.centerline, a + (b - a) * i / n).position);
  return out;
}

double usable_end(const Drift& d, double margin) {
  double end = d.length() - (d.cap_end ? margin : 0.0);
  if (d.infra.door) end = std::min(end, d.length() - 1.5 - margin);
  return end;
}

namespace {

struct Router {
  const MineLayout& layout;
  double margin;
  std::vector<std::vector<std::pair<double, int>>> children;
  std::vector<std::vector<Eigen::Vector3d>> legs;
  std::vector<Eigen::Vector3d> cur;

  void go(const std::vector<Eigen::Vector3d>& pts) {
    for (const auto& p : pts)
      if (cur.empty() || (cur.back() - p).norm() > 1e-6) cur.push_back(p);
  }
  void turn_back() {
    if (cur.size() >= 2) legs.push_back(cur);
    cur = {cur.back()};
  }
  void visit(int i, double start, bool come_back) {
    const Drift& d = layout.drifts[i];
    const double end = usable_end(d, margin);
    double s = start;
    for (const auto& [at, c] : children[i]) {
      if (at < s || at > end) continue;
      go(sub_path(d, s, at));
      s = at;
      visit(c, 0.0, true);
    }
    go(sub_path(d, s, end));
    if (come_back) {
      turn_back();
      go(sub_path(d, end, start));
    }
  }
};

}  // namespace

std::vector<std::vector<Eigen::Vector3d>> mapping_route(const MineLayout& layout,
                                                        double end_margin_m) {
  Router r{layout,
           end_margin_m,
           std::vector<std::vector<std::pair<double, int>>>(layout.drifts.size()),
           {},
           {}};
  for (std::size_t i = 0; i < layout.drifts.size(); ++i) {
    const Drift& d = layout.drifts[i];
    if (d.parent < 0 || !d.in_map || d.type == SectionType::niche) continue;
    if (usable_end(d, end_margin_m) < 3.0) continue;
    const Drift& p = layout.drifts[d.parent];
    r.children[d.parent].emplace_back(project_onto(p.centerline, d.centerline.front()),
                                      static_cast<int>(i));
  }
  for (auto& c : r.children) std::sort(c.begin(), c.end());
  r.visit(layout.mapping_root, end_margin_m, false);
  if (r.cur.size() >= 2) r.legs.push_back(r.cur);
  return r.legs;
}

}  // namespace adit::sim
