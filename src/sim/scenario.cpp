#include "adit/sim/scenario.hpp"

#include <cmath>
#include <stdexcept>

#include "adit/sim/grid.hpp"
#include "adit/sim/presets.hpp"
#include "adit/sim/random.hpp"
#include "route.hpp"
#include "scenario_steps.hpp"
#include "text_out.hpp"

namespace adit::sim {
namespace detail {

json matrix_json(const Eigen::Matrix4d& M) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(M(r, c));
  return a;
}

json vec_json(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

std::string frame_name(std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu.pcd", i);
  return buf;
}

std::vector<Pose> resample(const SimTrajectory& traj, double rate, const Eigen::Isometry3d& T) {
  std::vector<Pose> out;
  const double step = 1.0 / rate;
  for (long k = 0;; ++k) {
    const double t = traj.start() + k * step;
    if (t > traj.end() + 1e-9) break;
    Pose p = traj.at(t);
    const Eigen::Isometry3d X = T * p.isometry();
    p.position = X.translation();
    p.orientation = Eigen::Quaterniond(X.linear());
    out.push_back(p);
  }
  return out;
}

MotionConfig motion_for(const SensorSpec& s) {
  if (s.kind == SensorKind::spinning_multibeam) return vehicle_motion();
  MotionConfig m = walking_motion();
  if (s.kind == SensorKind::flash) {
    m.speed_mps = 1.0;
    m.height_m = 1.3;
    m.look_sweep_deg = 35.0;
    m.look_pitch_deg = 10.0;
  }
  return m;
}

// The sensor as this scenario runs it: its own spec, or with the scenario's range noise.
SensorSpec scenario_sensor(const ScenarioConfig& c, const std::string& name) {
  SensorSpec s = sensor(name);
  if (c.range_sigma_m > 0) s.range_sigma_m = c.range_sigma_m;
  return s;
}

}  // namespace detail

namespace {

namespace fs = std::filesystem;
using detail::fixed;
using detail::json;
using detail::matrix_json;
using detail::vec_json;

void validate(const ScenarioConfig& c) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("simulate: " + what);
  };
  if (!(c.map_voxel_m > 0.01 && c.map_voxel_m <= 2)) bad("map_voxel_m must be in (0.01, 2] m");
  if (!(c.local_voxel_m >= 0 && c.local_voxel_m <= 2)) bad("local_voxel_m must be in [0, 2] m");
  if (!(c.range_sigma_m >= 0 && c.range_sigma_m <= 0.5)) bad("range_sigma_m must be in [0, 0.5] m");
  if (!(c.map_frame_spacing_m > 0.1)) bad("map_frame_spacing_m must be > 0.1 m");
  if (c.sensors.empty()) bad("no sensors given");
  for (const auto& s : c.sensors) (void)sensor(s);
  (void)sensor(c.mapping_sensor);
  if (c.lengths_m.empty()) bad("no section lengths given");
  for (double l : c.lengths_m)
    if (!(l >= 2 && l <= 500)) bad("section lengths must be in [2, 500] m");
  if (c.sections < 0 || c.sections > 1000) bad("sections must be in [0, 1000]");
  if (c.negative_sections < 0 || c.negative_sections > 100)
    bad("negative_sections must be in [0, 100]");
  if (c.gcp_count < 3 || c.gcp_count > 1000) bad("gcp_count must be in [3, 1000]");
  if (c.flash_frame_stride < 1) bad("flash_frame_stride must be >= 1");
  if (c.num_threads < 1 || c.num_threads > 64) bad("threads must be in [1, 64]");
  if (!(c.trajectory_rate_hz > 0 && c.trajectory_rate_hz <= 1000))
    bad("trajectory_rate_hz must be in (0, 1000]");
  if (!(c.excavation_m >= 0 && c.excavation_m <= 200)) bad("excavation_m must be in [0, 200] m");
}

std::vector<DustCloud> global_dust(const MineLayout& layout, Random& rng) {
  std::vector<DustCloud> out;
  for (const Drift& d : layout.drifts) {
    if (d.type == SectionType::niche) continue;
    for (double s = rng.uniform(20, 80); s < d.length() - 5; s += rng.uniform(90, 180)) {
      DustCloud c;
      c.centre = point_at(d.centerline, s).position + Eigen::Vector3d(0, 0, rng.uniform(1.5, 3.0));
      c.radius_m = rng.uniform(1.0, 2.0);
      c.returns_per_m = rng.uniform(0.05, 0.2);
      out.push_back(c);
    }
  }
  return out;
}

// The mapping frame: the mapping run's first position and heading, z up; the map's origin the
// grid position rounded down to 100 m.
detail::MappingFrame mapping_frame(const SimTrajectory& mtraj, const GridPlacement& grid) {
  detail::MappingFrame f;
  const Pose first = mtraj.samples().front();
  const Eigen::Vector3d fx = first.orientation * Eigen::Vector3d::UnitX();
  const double psi = std::atan2(fx.y(), fx.x());
  f.T_W_M.linear() = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f.T_W_M.translation() = first.position;
  f.T_M_W = f.T_W_M.inverse();
  f.M_to_G.scale = grid.mine_to_grid.scale;
  f.M_to_G.yaw_rad = std::remainder(grid.mine_to_grid.yaw_rad + psi, 2 * M_PI);
  f.M_to_G.translation = grid.mine_to_grid.apply(f.T_W_M.translation());
  f.map_origin = Eigen::Vector3d(std::floor(f.M_to_G.translation.x() / 100.0) * 100.0,
                                 std::floor(f.M_to_G.translation.y() / 100.0) * 100.0, 0.0);
  f.epsg = grid.epsg;
  return f;
}

json sensors_json(const ScenarioConfig& config) {
  json out = json::object();
  for (const auto& name : config.sensors) {
    const SensorSpec s = detail::scenario_sensor(config, name);
    out[name] = {{"description", s.description},
                 {"frame_rate_hz", s.frame_rate_hz},
                 {"rays_per_second", rays_per_second(s)},
                 {"min_range_m", s.min_range_m},
                 {"max_range_m", s.max_range_m},
                 {"range_sigma_m", s.range_sigma_m},
                 {"dropout_probability", s.dropout_probability},
                 {"frame_stride", s.kind == SensorKind::flash ? config.flash_frame_stride : 1}};
  }
  return out;
}

json manifest_json(const detail::Scene& s, const MeshConfig& mesh, const GridPlacement& grid,
                   const detail::MapRun& map, const ScenarioSummary& summary, json gcp_json,
                   json sections) {
  json manifest;
  manifest["format"] = "adit-sim-manifest";
  manifest["version"] = 1;
  manifest["generator"] = {{"command", "adit-map simulate"},
                           {"preset", s.config.preset},
                           {"seed", s.config.seed},
                           {"mesh_resolution_m", mesh.resolution_m},
                           {"triangles", summary.triangles}};
  if (s.config.range_sigma_m > 0) manifest["generator"]["range_sigma_m"] = s.config.range_sigma_m;
  manifest["frames"] = {
      {"mapping",
       "the mapping run's own frame: origin at its first pose, x along its first heading, z up; "
       "metres"},
      {"grid",
       "EPSG:32652 WGS 84 / UTM zone 52N easting, northing, ellipsoidal height; grid = "
       "mapping_to_grid(mapping)"},
      {"map",
       "grid coordinates minus map_origin (the map_grid.las offset); T_map_scan targets this "
       "frame"},
      {"scan",
       "a section's local frame: its first trajectory pose (sensor x forward, y left, z up)"},
      {"raw_frame",
       "a raw frame's points are in the sensor frame at each point's own time (not deskewed)"}};
  manifest["crs"] = {{"epsg", grid.epsg},
                     {"name", grid.crs_name},
                     {"latitude_deg", grid.latitude_deg},
                     {"longitude_deg", grid.longitude_deg},
                     {"ellipsoidal_height_m", grid.ellipsoidal_height_m},
                     {"point_scale", grid.point_scale},
                     {"elevation_factor", grid.elevation_factor},
                     {"convergence_deg", grid.convergence_deg}};
  manifest["mapping_to_grid"] = {
      {"scale", s.frame.M_to_G.scale},
      {"yaw_rad", s.frame.M_to_G.yaw_rad},
      {"translation", vec_json(s.frame.M_to_G.translation)},
      {"matrix", matrix_json(s.frame.M_to_G.matrix())},
      {"definition", "grid = scale * Rz(yaw_rad) * mapping + translation"}};
  manifest["map_origin"] = vec_json(s.frame.map_origin);
  manifest["map"] = {
      {"sensor", s.config.mapping_sensor},
      {"motion", "vehicle"},
      {"voxel_m", s.config.map_voxel_m},
      {"points", map.points},
      {"frame_spacing_m", s.config.map_frame_spacing_m},
      {"frames_used", map.frames_used},
      {"frames_total", map.frames_total},
      {"route_length_m", summary.mapping_length_m},
      {"mapping", {{"cloud", "map/map_mapping.las"}, {"trajectory", "map/trajectory_mapping.tum"}}},
      {"grid",
       {{"cloud", "map/map_grid.las"},
        {"trajectory", "map/trajectory_grid.tum"},
        {"origin", vec_json(s.frame.map_origin)}}},
      {"frames_dir", s.config.mapping_raw ? json("map/frames") : json(nullptr)},
      {"times", s.config.mapping_raw ? json("map/times.txt") : json(nullptr)},
      {"imu", s.config.mapping_raw ? json("map/imu.csv") : json(nullptr)}};
  if (!s.headings.empty()) {
    json faces = json::array();
    for (const auto& h : s.headings)
      faces.push_back({{"drift", s.layout.drifts[h.drift].name},
                       {"old_face_m", h.cut_m},
                       {"advance_m", h.advance_m},
                       {"old_face_map", vec_json(s.frame.M_to_G.apply(s.frame.T_M_W * h.face) -
                                                 s.frame.map_origin)},
                       {"axis_map", vec_json(Eigen::AngleAxisd(s.frame.M_to_G.yaw_rad,
                                                               Eigen::Vector3d::UnitZ()) *
                                             (s.frame.T_M_W.linear() * h.axis))}});
    manifest["map"]["predates_excavation"] = {
        {"advance_m", s.config.excavation_m},
        {"headings", faces},
        {"note",
         "the map holds each heading's old face and nothing past it; map sections are taken "
         "across the old faces, so part of each scan is rock the map never saw"}};
  }
  manifest["control_points"] = std::move(gcp_json);
  manifest["sensors"] = sensors_json(s.config);
  manifest["labels"] = {{"rock", static_cast<int>(PointLabel::rock)},
                        {"infrastructure", static_cast<int>(PointLabel::infrastructure)},
                        {"dust", static_cast<int>(PointLabel::dust)},
                        {"moving", static_cast<int>(PointLabel::moving)}};
  manifest["imu"] = {
      {"columns", "t,gx,gy,gz,ax,ay,az"},
      {"units", "s, rad/s, m/s^2 (specific force: +9.81 on z at rest), sensor frame"},
      {"rate_hz", map.imu_rate_hz}};
  manifest["sections"] = std::move(sections);
  return manifest;
}

}  // namespace

ScenarioSummary generate_scenario(const ScenarioConfig& config, const fs::path& out,
                                  const ProgressFn& progress) {
  validate(config);
  const MineLayout layout = make_layout(config.preset, config.seed);
  const std::vector<ExcavatedHeading> headings = plan_excavation(layout, config.excavation_m);
  if (config.excavation_m > 0 && headings.empty())
    throw std::invalid_argument("simulate: preset '" + config.preset +
                                "' has no dead-end heading long enough to have advanced " +
                                fixed(config.excavation_m, 1) + " m");
  MeshConfig mesh_config = config.mesh;
  if (config.preset == "large" && mesh_config.resolution_m < 0.3) mesh_config.resolution_m = 0.3;
  if (progress) progress("mine", 0, 1);
  const Mine mine = build_mine(layout, mesh_config, config.seed);
  const RayCaster caster(mine.mesh);
  if (progress) progress("mine", 1, 1);
  Random rng(stream_seed(config.seed, "scenario"));
  const GridPlacement grid = make_grid_placement(config.seed);

  fs::create_directories(out / "map");
  fs::create_directories(out / "sections");
  ScenarioSummary summary;
  summary.triangles = mine.mesh.size();
  const World world{
      &mine.mesh, &caster, config.dust ? global_dust(layout, rng) : std::vector<DustCloud>{}, {}};

  const SensorSpec mspec = detail::scenario_sensor(config, config.mapping_sensor);
  const SimTrajectory mtraj = make_trajectory(mapping_route(layout, 2.5), detail::motion_for(mspec),
                                              0.0, stream_seed(config.seed, "mapping"));
  summary.mapping_length_m = mtraj.length();
  const detail::Scene scene{config,   out,    progress, layout,
                            headings, caster, world,    mapping_frame(mtraj, grid)};
  const detail::MapRun map = detail::simulate_mapping_run(scene, mtraj, summary);
  json gcp = detail::write_control_points(scene, rng);
  const std::vector<detail::Plan> plans = detail::plan_sections(config, layout, headings, rng);
  json sections = json::array();
  for (std::size_t i = 0; i < plans.size(); ++i)
    sections.push_back(detail::simulate_section(scene, plans[i], i, summary));
  summary.sections = plans.size();

  const json manifest =
      manifest_json(scene, mesh_config, grid, map, summary, std::move(gcp), std::move(sections));
  summary.manifest = out / "manifest.json";
  std::ofstream m = detail::open_text(summary.manifest);
  m << manifest.dump(2) << '\n';
  detail::close_text(m, summary.manifest);
  return summary;
}

}  // namespace adit::sim
