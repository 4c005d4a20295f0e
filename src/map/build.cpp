#include "adit/map/build.hpp"

#include <octomap/OcTree.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "adit/registration/point_index.hpp"

namespace adit::map {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Viewpoint index of each kept point: nearest pose in time when the cloud's times fall
// inside the trajectory's span, else nearest pose in space.
std::vector<int> assign_viewpoints(const PointCloud& cloud, const std::vector<int>& kept,
                                   const registration::Points& kept_points, const Trajectory& traj,
                                   const registration::Points& views, std::string& how) {
  std::vector<int> vp(kept.size(), 0);
  if (cloud.has_time()) {
    const double t0 = traj.poses.front().t - 1.0, t1 = traj.poses.back().t + 1.0;
    std::size_t inside = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (const int i : kept) {
      inside += cloud.time[i] >= t0 && cloud.time[i] <= t1;
      lo = std::min(lo, cloud.time[i]);
      hi = std::max(hi, cloud.time[i]);
    }
    // Times count only when they fall in the trajectory's span and cover most of it (a
    // format's constant or per-sweep time field must not send every point to one pose).
    const double span = traj.poses.back().t - traj.poses.front().t;
    if (inside * 10 >= kept.size() * 9 && span > 0.0 && hi - lo >= 0.5 * span) {
      std::vector<double> times;
      for (const auto& p : traj.poses) times.push_back(p.t);
      for (std::size_t k = 0; k < kept.size(); ++k) {
        const double t = cloud.time[kept[k]];
        auto it = std::lower_bound(times.begin(), times.end(), t);
        std::size_t j = static_cast<std::size_t>(it - times.begin());
        if (j == times.size() || (j > 0 && t - times[j - 1] < times[j] - t)) j = j ? j - 1 : 0;
        vp[k] = static_cast<int>(j);
      }
      how = "trajectory (time)";
      return vp;
    }
  }
  const registration::PointIndex index(views);
  for (std::size_t k = 0; k < kept.size(); ++k) vp[k] = index.nearest(kept_points[k]).index;
  how = "trajectory (nearest pose)";
  return vp;
}

std::vector<std::byte> build_occupancy(const registration::Points& points,
                                       const std::vector<int>& viewpoint,
                                       const registration::Points& views, const BuildConfig& c) {
  octomap::OcTree tree(c.occupancy_resolution);
  if (viewpoint.empty()) {
    for (const auto& p : points) tree.updateNode(p.x(), p.y(), p.z(), true, true);
  } else {
    std::vector<octomap::Pointcloud> groups(views.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      groups[viewpoint[i]].push_back(points[i].x(), points[i].y(), points[i].z());
    for (std::size_t v = 0; v < views.size(); ++v) {
      if (groups[v].size() == 0) continue;
      tree.insertPointCloud(groups[v], octomap::point3d(views[v].x(), views[v].y(), views[v].z()),
                            c.max_ray_length, true, true);
    }
  }
  tree.updateInnerOccupancy();
  tree.prune();
  std::ostringstream out;
  tree.writeBinary(out);
  const std::string s = out.str();
  std::vector<std::byte> bytes(s.size());
  std::transform(s.begin(), s.end(), bytes.begin(), [](char ch) { return std::byte(ch); });
  return bytes;
}

// Spacing of the input (its own points), the isolated-point radius it calls for, and the
// surface measured as the Localizer measures scans.
void measure_input(const registration::Points& points, const BuildConfig& c, BuildStats& s) {
  registration::SurfaceStatsConfig spacing_only = c.surface;
  spacing_only.min_radius = 0;  // the noise figure comes from the thinned cloud below
  spacing_only.radius_spacings = 0;
  const registration::SurfaceStats raw =
      points.size() >= 2
          ? registration::measure_surface(registration::PointIndex(points), spacing_only)
          : registration::SurfaceStats{};
  s.input_spacing_m = raw.spacing_m;
  s.input_spacing_p90_m = raw.spacing_p90_m;
  const auto& iso = c.downsample.isolated;
  s.isolated_radius = iso.radius;
  if (c.isolated_adapts && iso.enabled)
    s.isolated_radius = std::max<double>(
        iso.radius, raw.spacing_p90_m * std::sqrt(c.isolated_expected * iso.min_neighbors / M_PI));
}

}  // namespace

MapContents build_map(const PointCloud& input, const Trajectory& trajectory, const std::string& crs,
                      const BuildConfig& c, const BuildProgress& progress, BuildStats* stats_out) {
  if (input.empty()) throw std::invalid_argument("the map cloud has no points");
  check_consistent(input);
  const auto report = [&](std::string_view stage, double f) {
    if (progress) progress(stage, f);
  };
  BuildStats stats;
  stats.input_points = input.size();
  MapContents out;
  out.crs = crs;
  const Bounds b = bounds(input);
  out.origin = (0.5 * (b.min + b.max)).array().round().matrix();
  PointCloud cloud = input;
  set_origin(cloud, out.origin);

  report("measuring", 0.0);
  auto t = Clock::now();
  measure_input(cloud.points, c, stats);
  const registration::Points fine = registration::thinned(cloud.points, c.surface_cell);
  if (fine.size() >= 2)
    stats.surface = registration::measure_surface(registration::PointIndex(fine), c.surface);
  registration::DownsampleConfig dc = c.downsample;
  dc.isolated.radius = static_cast<float>(stats.isolated_radius);
  stats.seconds_measure = since(t);

  report("downsampling", 0.05);
  t = Clock::now();
  const registration::DownsampleResult ds = registration::downsample(cloud.points, dc);
  stats.seconds_downsample = since(t);
  stats.downsampled_points = ds.points.size();
  stats.isolated_removed = static_cast<std::size_t>(ds.num_isolated);
  stats.cell_size = ds.cell_size;
  if (ds.points.empty()) throw std::invalid_argument("downsampling left no points");

  report("normals", 0.15);
  t = Clock::now();
  const registration::NormalEstimate ne = registration::estimate_normals(ds.points, c.normals);
  for (const auto& p : trajectory.poses)
    out.viewpoints.push_back((p.T.translation() - out.origin).cast<float>());
  std::vector<int> viewpoint;
  registration::Normals oriented;
  if (!out.viewpoints.empty()) {
    viewpoint = assign_viewpoints(cloud, ds.indices, ds.points, trajectory, out.viewpoints,
                                  stats.orientation);
    registration::Viewpoints v{out.viewpoints, viewpoint};
    oriented = registration::orient_toward_viewpoints(ds.points, ne.normals, v);
  } else {
    stats.orientation = "interior";
    oriented = registration::orient_toward_interior(ds.points, ne.normals, c.interior);
  }
  std::vector<int> kept_viewpoint;
  for (std::size_t i = 0; i < ds.points.size(); ++i) {
    if (!ne.valid[i] || !oriented[i].allFinite()) {
      ++stats.invalid_normals_dropped;
      continue;
    }
    out.points.push_back(ds.points[i]);
    out.normals.push_back(oriented[i]);
    if (!viewpoint.empty()) kept_viewpoint.push_back(viewpoint[i]);
  }
  stats.seconds_normals = since(t);
  if (out.points.empty()) throw std::invalid_argument("no point has a valid normal");
  registration::measure_residual(fine, registration::PointIndex(out.points), out.normals,
                                 c.surface_search_radius, stats.surface, c.surface);

  report("FPFH", 0.35);
  t = Clock::now();
  registration::FpfhResult f = registration::compute_fpfh(out.points, out.normals, c.fpfh);
  out.features = std::move(f.features);
  stats.invalid_features = static_cast<std::size_t>(f.num_invalid);
  stats.seconds_fpfh = since(t);

  if (c.occupancy_resolution > 0.0) {
    report("occupancy", 0.8);
    t = Clock::now();
    out.occupancy = build_occupancy(out.points, kept_viewpoint, out.viewpoints, c);
    stats.seconds_occupancy = since(t);
  }
  report("done", 1.0);
  out.build_json = build_config_json(c, stats);
  if (stats_out) *stats_out = stats;
  return out;
}

std::string build_config_json(const BuildConfig& c, const BuildStats& s) {
  const bool octree = c.downsample.mode == registration::CellMode::octree;
  nlohmann::json j{
      {"downsample",
       {{"mode", octree ? "octree" : "voxel"},
        {"voxel_size", s.cell_size},  // the cell edge used, in either mode
        {"octree_level", octree ? nlohmann::json(c.downsample.octree_level) : nlohmann::json()},
        {"cell_size", s.cell_size},
        {"isolated_removal",
         {{"enabled", c.downsample.isolated.enabled},
          {"radius", s.isolated_radius},
          {"configured_radius", c.downsample.isolated.radius},
          {"min_neighbors", c.downsample.isolated.min_neighbors}}}}},
      {"normals",
       {{"radius", c.normals.radius},
        {"max_neighbors", c.normals.max_neighbors},
        {"min_neighbors", c.normals.min_neighbors},
        {"orientation", s.orientation}}},
      {"fpfh", {{"radius", c.fpfh.radius}, {"max_neighbors", c.fpfh.max_neighbors}}},
      {"occupancy", {{"resolution", c.occupancy_resolution}, {"max_ray_length", c.max_ray_length}}},
      {"surface",
       {{"input_spacing_m", s.input_spacing_m},
        {"input_spacing_p90_m", s.input_spacing_p90_m},
        {"cell", c.surface_cell},
        {"samples", s.surface.samples},
        {"spacing_m", s.surface.spacing_m},
        {"spacing_p90_m", s.surface.spacing_p90_m},
        {"radius_m", s.surface.radius_m},
        {"noise_samples", s.surface.noise_samples},
        {"noise_m", s.surface.noise_m},
        {"noise_p90_m", s.surface.noise_p90_m},
        {"residual_samples", s.surface.residual_samples},
        {"residual_m", s.surface.residual_m}}},
      {"stats",
       {{"input_points", s.input_points},
        {"downsampled_points", s.downsampled_points},
        {"isolated_removed", s.isolated_removed},
        {"invalid_normals_dropped", s.invalid_normals_dropped},
        {"invalid_features", s.invalid_features}}}};  // no timings: packing is reproducible
  return j.dump();
}

}  // namespace adit::map
