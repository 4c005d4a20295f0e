// The mapping run and the ground control points of a scenario (scenario_steps.hpp).

#include <cmath>
#include <cstdio>

#include "adit/io/write.hpp"
#include "adit/sim/imu.hpp"
#include "route.hpp"
#include "scenario_steps.hpp"
#include "text_out.hpp"
#include "voxel_accumulator.hpp"

namespace adit::sim::detail {
namespace {

namespace fs = std::filesystem;

// The mapping run keeps a frame every map_frame_spacing_m of travel or half a radian of turn.
std::vector<std::size_t> map_frames(const SimTrajectory& mtraj, const std::vector<double>& times,
                                    double spacing_m) {
  std::vector<std::size_t> out;
  Eigen::Vector3d last_p = Eigen::Vector3d::Constant(1e30);
  Eigen::Quaterniond last_q = Eigen::Quaterniond::Identity();
  for (std::size_t i = 0; i < times.size(); ++i) {
    const Pose p = mtraj.at(times[i]);
    if ((p.position - last_p).norm() >= spacing_m || last_q.angularDistance(p.orientation) > 0.5) {
      out.push_back(i);
      last_p = p.position;
      last_q = p.orientation;
    }
  }
  return out;
}

// map/: the cloud in the mapping and the grid frame (LAS 1.2, point format 0: what survey
// tools read everywhere) and the trajectories, without what was dug after the run.
void write_map(const Scene& s, const SimTrajectory& mtraj, const PointCloud& map_mapping) {
  const MappingFrame& f = s.frame;
  PointCloud map_grid = map_mapping;
  map_grid.origin = f.map_origin;
  for (std::size_t i = 0; i < map_grid.size(); ++i)
    map_grid.points[i] =
        (f.M_to_G.apply(map_mapping.points[i].cast<double>()) - f.map_origin).cast<float>();
  map_grid.crs.epsg = f.epsg;
  io::WriteOptions las12;
  las12.las_minor_version = 2;
  io::write_cloud(s.out / "map" / "map_mapping.las", map_mapping, io::Format::las, las12);
  io::write_cloud(s.out / "map" / "map_grid.las", map_grid, io::Format::las, las12);
  std::vector<Pose> mposes = resample(mtraj, s.config.trajectory_rate_hz, f.T_M_W);
  std::erase_if(mposes, [&](const Pose& p) { return s.excavated(f.T_W_M * p.position); });
  write_tum(s.out / "map" / "trajectory_mapping.tum", mposes);
  const Eigen::Quaterniond qg(Eigen::AngleAxisd(f.M_to_G.yaw_rad, Eigen::Vector3d::UnitZ()));
  for (Pose& p : mposes) {
    p.position = f.M_to_G.apply(p.position);
    p.orientation = qg * p.orientation;
  }
  write_tum(s.out / "map" / "trajectory_grid.tum", mposes, 4);
}

}  // namespace

MapRun simulate_mapping_run(const Scene& s, const SimTrajectory& mtraj, ScenarioSummary& summary) {
  const ScenarioConfig& config = s.config;
  const MappingFrame& f = s.frame;
  const SensorSpec spec = scenario_sensor(config, config.mapping_sensor);
  const std::vector<double> all_times = frame_times(spec, mtraj);
  const std::vector<std::size_t> map_index =
      map_frames(mtraj, all_times, config.map_frame_spacing_m);
  std::vector<double> map_times;
  for (std::size_t i : map_index) map_times.push_back(all_times[i]);

  const FrameEffects effects{true, config.dust, false};
  VoxelAccumulator map_acc(config.map_voxel_m);
  const std::vector<double>& run_times = config.mapping_raw ? all_times : map_times;
  if (config.mapping_raw) fs::create_directories(s.out / "map" / "frames");
  std::size_t next_map = 0;
  summary.rays += run_frames(
      s.world, spec, mtraj, run_times, effects, stream_seed(config.seed, "mapping_frames"), f.T_M_W,
      config.num_threads,
      [&](std::size_t i, const SimFrame& frame) {
        const std::size_t global = config.mapping_raw ? i : map_index[i];
        if (config.mapping_raw)
          io::write_cloud(s.out / "map" / "frames" / frame_name(global), frame.raw,
                          io::Format::pcd);
        const bool use =
            !config.mapping_raw || (next_map < map_index.size() && map_index[next_map] == global);
        if (!use) return;
        ++next_map;
        for (std::size_t j = 0; j < frame.ref.size(); ++j)
          if (!s.excavated(f.T_W_M * frame.ref[j]))
            map_acc.add(frame.ref[j], frame.raw.intensity[j], frame.raw.classification[j],
                        frame.raw.time[j]);
      },
      s.progress, "mapping run");
  if (!s.headings.empty()) {  // the old faces, as the mapping run saw them
    Random face_rng(stream_seed(config.seed, "old_faces"));
    for (const auto& p : old_face_points(s.layout, s.headings, 0.5 * config.map_voxel_m, face_rng))
      map_acc.add(f.T_M_W * p, 0.4f, static_cast<std::uint8_t>(PointLabel::rock), 0.0);
  }
  if (config.mapping_raw) {
    std::ofstream t = open_text(s.out / "map" / "times.txt");
    for (double x : all_times) t << fixed(x, 6) << '\n';
    close_text(t, s.out / "map" / "times.txt");
    write_imu(s.out / "map" / "imu.csv",
              simulate_imu(mtraj, ImuConfig{}, true, stream_seed(config.seed, "mapping_imu")));
  }
  if (s.progress) s.progress("map cloud", 0, 1);
  PointCloud map_mapping = map_acc.extract(Eigen::Vector3d::Zero());
  map_mapping.time.clear();
  write_map(s, mtraj, map_mapping);
  if (s.progress) s.progress("map cloud", 1, 1);
  summary.map_points = map_mapping.size();
  return {map_mapping.size(), map_times.size(), all_times.size(), motion_for(spec).rate_hz};
}

json write_control_points(const Scene& s, Random& rng) {
  const ScenarioConfig& config = s.config;
  const MineLayout& layout = s.layout;
  // Evenly along the in-map drifts, alternating walls.
  std::vector<std::pair<int, double>> spots;
  double total = 0;
  for (const Drift& d : layout.drifts)
    if (d.in_map && d.type != SectionType::niche) total += usable_end(d, 3.0);
  const double spacing = total / config.gcp_count;
  double carry = 0.5 * spacing;
  for (std::size_t i = 0; i < layout.drifts.size(); ++i) {
    const Drift& d = layout.drifts[i];
    if (!d.in_map || d.type == SectionType::niche) continue;
    const double end = usable_end(d, 3.0);
    double at = carry + (d.parent >= 0 ? 4.0 : 3.0);
    for (; at < end; at += spacing) spots.emplace_back(static_cast<int>(i), at);
    carry = std::max(0.0, at - end);
  }
  std::ofstream g = open_text(s.out / "gcp.csv");
  g << "id,x,y,z,E,N,H\n";
  int n = 0;
  for (std::size_t k = 0; k < spots.size(); ++k) {
    const Drift& d = layout.drifts[spots[k].first];
    const PathPoint pp = point_at(d.centerline, spots[k].second);
    if (s.excavated(pp.position)) continue;  // surveyed before that rock was dug
    const Eigen::Vector3d side =
        Eigen::Vector3d(-pp.tangent.y(), pp.tangent.x(), 0).normalized() * (k % 2 ? -1.0 : 1.0);
    const Eigen::Vector3d o = pp.position + Eigen::Vector3d(0, 0, 1.6);
    const RayHit h = s.caster.cast(o.cast<float>(), side.cast<float>(), 0.1f, 10.0f);
    if (!h.hit) continue;
    const Eigen::Vector3d pm = s.frame.T_M_W * (o + side * h.distance);
    const Eigen::Vector3d pg = s.frame.M_to_G.apply(pm);
    char id[16];
    std::snprintf(id, sizeof id, "GCP%02d", ++n);
    const double e = rng.normal(0, config.gcp_sigma_m), nn = rng.normal(0, config.gcp_sigma_m),
                 hh = rng.normal(0, config.gcp_sigma_m);
    g << id << ',' << fixed(pm.x(), 4) << ',' << fixed(pm.y(), 4) << ',' << fixed(pm.z(), 4) << ','
      << fixed(pg.x() + e, 4) << ',' << fixed(pg.y() + nn, 4) << ',' << fixed(pg.z() + hh, 4)
      << '\n';
  }
  close_text(g, s.out / "gcp.csv");
  return {{"file", "gcp.csv"},
          {"count", n},
          {"columns", "id,x,y,z (mapping frame, exact),E,N,H (grid, with survey noise)"},
          {"survey_sigma_m", config.gcp_sigma_m}};
}

}  // namespace adit::sim::detail
