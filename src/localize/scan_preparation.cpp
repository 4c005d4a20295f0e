#include "scan_preparation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <tuple>

#include "adit/ms_since.hpp"

namespace adit::localize::detail {
namespace {

using registration::Normals;
using registration::Points;

// Keeps the points (and their normals) whose normal is valid.
void drop_invalid(Points& points, Normals& normals) {
  Points p;
  Normals n;
  p.reserve(points.size());
  n.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (normals[i].allFinite()) {
      p.push_back(points[i]);
      n.push_back(normals[i]);
    }
  points.swap(p);
  normals.swap(n);
}

Normals oriented_normals(const Points& points, const registration::NormalConfig& nc,
                         const RayOrigins& origins, const registration::InteriorConfig& ic) {
  const auto estimate = registration::estimate_normals(points, nc);
  if (origins.positions.empty())
    return registration::orient_toward_interior(points, estimate.normals, ic);
  registration::Viewpoints vp;
  vp.positions = origins.positions;
  return registration::orient_toward_viewpoints(points, estimate.normals, vp);
}

double points_per_cell(const Points& points, double edge) {
  std::set<std::tuple<int, int, int>> cells;
  for (const auto& p : points)
    cells.emplace(static_cast<int>(std::floor(p.x() / edge)),
                  static_cast<int>(std::floor(p.y() / edge)),
                  static_cast<int>(std::floor(p.z() / edge)));
  return cells.empty() ? 1.0 : static_cast<double>(points.size()) / cells.size();
}

// The scan's surface, measured as the map's was at pack time: spacing and noise of the fine
// cloud, and its fine points against its own coarse cloud's planes, as verification does.
void measure(PreparedScan& s, const LocalizerConfig& config) {
  if (s.fine.size() < 2 || s.coarse.empty()) return;
  s.surface = registration::measure_surface(registration::PointIndex(s.fine), config.scan_surface);
  registration::measure_residual(s.fine, registration::PointIndex(s.coarse), s.coarse_normals,
                                 config.verification.search_radius, s.surface, config.scan_surface);
}

}  // namespace

PreparedScan prepare_scan(const PointCloud& scan, const Trajectory& trajectory,
                          const LocalizerConfig& config) {
  PreparedScan s;
  for (const auto& pose : trajectory.poses)
    s.origins.positions.push_back((pose.T.translation() - scan.origin).cast<float>());
  s.orientation = s.origins.positions.empty() ? "interior" : "trajectory";

  using Clock = std::chrono::steady_clock;
  auto t = Clock::now();
  auto lap = [&t] {
    const auto now = Clock::now();
    const double ms = ms_between(t, now);
    t = now;
    return ms;
  };
  // Isolated points are removed once, from the raw cloud; both clouds come from the rest.
  auto fine_cfg = config.fine;
  auto coarse_cfg = config.coarse;
  const auto fine = registration::downsample(scan.points, fine_cfg);
  coarse_cfg.isolated.enabled = false;
  s.coarse = registration::downsample(fine.points, coarse_cfg).points;
  s.fine = fine.points;
  s.ms_downsample = lap();
  s.coarse_normals = oriented_normals(s.coarse, config.coarse_normals, s.origins, config.interior);
  s.fine_normals = oriented_normals(s.fine, config.fine_normals, s.origins, config.interior);
  s.ms_normals = lap();
  measure(s, config);
  s.ms_measure = lap();
  drop_invalid(s.fine, s.fine_normals);
  s.fine_icp = registration::evenly_spaced(s.fine, config.icp_max_points);
  for (const auto& p : s.coarse) s.centroid += p.cast<double>();
  if (!s.coarse.empty()) s.centroid /= static_cast<double>(s.coarse.size());
  for (const auto& p : s.coarse)
    s.radius = std::max(s.radius, (p.cast<double>() - s.centroid).norm());
  s.coarse_icp = registration::evenly_spaced(s.coarse, config.icp_coarse_max_points);
  s.ms_normals += lap();
  // The coarse cloud keeps every point (RANSAC validates against all of them); FPFH marks
  // points without a normal invalid, and matching skips them.
  s.features = registration::compute_fpfh(s.coarse, s.coarse_normals, config.fpfh);
  s.ms_fpfh = lap();
  s.points_per_cell = points_per_cell(s.fine, config.verdict.correlation_length);
  return s;
}

}  // namespace adit::localize::detail
