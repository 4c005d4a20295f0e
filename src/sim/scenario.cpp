#include "adit/sim/scenario.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "adit/io/write.hpp"
#include "adit/sim/grid.hpp"
#include "adit/sim/imu.hpp"
#include "adit/sim/presets.hpp"
#include "adit/sim/random.hpp"
#include "adit/sim/scan.hpp"
#include "excavation.hpp"
#include "route.hpp"
#include "text_out.hpp"
#include "voxel_accumulator.hpp"

namespace adit::sim {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using detail::fixed;

json matrix_json(const Eigen::Matrix4d& M) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(M(r, c));
  return a;
}
json vec_json(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

template <class F>
void parallel_for(std::size_t n, int threads, F&& f) {
  const int t = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int k = 0; k < t; ++k)
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < n; i = next++) f(i);
    });
  for (auto& th : pool) th.join();
}

struct SimFrame {
  PointCloud raw;                    // sensor frame at each point's time
  std::vector<Eigen::Vector3d> ref;  // points in the reference frame (deskewed, exact poses)
};

// Simulates `times` in chunks; `consume(index, frame)` runs on the calling thread in order.
template <class Consume>
std::size_t run_frames(const World& world, const SensorSpec& spec, const Trajectory& traj,
                       const std::vector<double>& times, const FrameEffects& fx, std::uint64_t seed,
                       const Eigen::Isometry3d& T_ref_world, int threads, Consume&& consume,
                       const ProgressFn& progress, const std::string& stage) {
  std::size_t rays = 0;
  const std::size_t chunk = 16;
  for (std::size_t begin = 0; begin < times.size(); begin += chunk) {
    const std::size_t n = std::min(chunk, times.size() - begin);
    std::vector<SimFrame> frames(n);
    parallel_for(n, threads, [&](std::size_t k) {
      const std::size_t i = begin + k;
      SimFrame& f = frames[k];
      f.raw = simulate_frame(world, spec, traj, times[i], fx, stream_seed(seed, "frame", i));
      f.ref.resize(f.raw.size());
      for (std::size_t j = 0; j < f.raw.size(); ++j) {
        const Pose p = traj.at(f.raw.time[j]);
        f.ref[j] = T_ref_world * (p.orientation * f.raw.points[j].cast<double>() + p.position);
      }
    });
    for (std::size_t k = 0; k < n; ++k) consume(begin + k, frames[k]);
    rays += n * frame_rays(spec, times[begin]).size();
    if (progress) progress(stage, begin + n, times.size());
  }
  return rays;
}

std::string frame_name(std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu.pcd", i);
  return buf;
}

std::vector<Pose> resample(const Trajectory& traj, double rate, const Eigen::Isometry3d& T) {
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
  if (c.threads < 1 || c.threads > 64) bad("threads must be in [1, 64]");
  if (!(c.trajectory_rate_hz > 0 && c.trajectory_rate_hz <= 1000))
    bad("trajectory_rate_hz must be in (0, 1000]");
  if (!(c.excavation_m >= 0 && c.excavation_m <= 200)) bad("excavation_m must be in [0, 200] m");
}

struct Plan {
  std::string id, sensor;
  double length = 0;
  int drift = 0;
  double from = 0, to = 0;
  SectionType type = SectionType::regular_drift;
  bool in_map = true;
};

std::vector<Plan> plan_sections(const ScenarioConfig& c, const MineLayout& layout,
                                const std::vector<ExcavatedHeading>& headings, Random& rng) {
  std::vector<Zone> zones = headings.empty() ? layout.zones : excavation_zones(layout, headings);
  std::vector<Zone> negatives;
  for (std::size_t i = 0; i < layout.drifts.size(); ++i) {
    const Drift& d = layout.drifts[i];
    if (!d.in_map && d.type != SectionType::niche && d.length() > c.negative_length_m + 4)
      negatives.push_back({static_cast<int>(i), 2.0, d.length() - 2.0, d.type});
  }
  const auto shuffle = [&](std::vector<Zone>& z) {
    for (std::size_t i = z.size(); i > 1; --i) std::swap(z[i - 1], z[rng.index(i)]);
  };
  std::vector<Zone> in_map;
  for (const Zone& z : zones)
    if (layout.drifts[z.drift].in_map) in_map.push_back(z);
  shuffle(in_map);
  std::vector<std::pair<std::string, double>> requests;
  const std::size_t ns = c.sensors.size(), nl = c.lengths_m.size();
  const std::size_t count = c.sections > 0 ? static_cast<std::size_t>(c.sections) : ns * nl;
  for (std::size_t k = 0; k < count; ++k)
    requests.emplace_back(c.sensors[k % ns], c.lengths_m[c.sections > 0 ? (k / ns) % nl : k / ns]);
  std::vector<Plan> out;
  const auto place = [&](const std::vector<Zone>& pool, std::size_t k, const std::string& s,
                         double len, bool positive) {
    for (std::size_t attempt = 0; attempt < pool.size(); ++attempt) {
      const Zone& z = pool[(k + attempt) % pool.size()];
      const Drift& d = layout.drifts[z.drift];
      const double lo = 2.0, hi = usable_end(d, 2.0) - len;
      if (hi < lo) continue;
      const double mid = 0.5 * (z.from_m + z.to_m) + rng.uniform(-2.0, 2.0);
      const double a = std::clamp(mid - 0.5 * len, lo, hi);
      Plan p;
      char id[64];
      if (positive)
        std::snprintf(id, sizeof id, "%s_%02.0fm_%02zu", s.c_str(), len, k);
      else
        std::snprintf(id, sizeof id, "negative_%s_%02zu", s.c_str(), k);
      p.id = id;
      p.sensor = s;
      p.length = len;
      p.drift = z.drift;
      const bool reverse = rng.chance(0.5);
      p.from = reverse ? a + len : a;
      p.to = reverse ? a : a + len;
      p.type = z.type;
      p.in_map = positive;
      out.push_back(p);
      return;
    }
    throw std::invalid_argument("simulate: preset '" + layout.preset +
                                "' has no drift long enough for a " + fixed(len, 0) + " m section");
  };
  if (in_map.empty()) throw std::invalid_argument("simulate: preset has no section zones");
  for (std::size_t k = 0; k < requests.size(); ++k)
    place(in_map, k, requests[k].first, requests[k].second, true);
  if (!negatives.empty())
    for (int k = 0; k < c.negative_sections; ++k)
      place(negatives, static_cast<std::size_t>(k), c.sensors[k % ns], c.negative_length_m, false);
  return out;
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
  const auto excavated = [&](const Eigen::Vector3d& p_mine) {
    return !headings.empty() && excavated_after_map(layout, headings, p_mine);
  };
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

  World world{
      &mine.mesh, &caster, config.dust ? global_dust(layout, rng) : std::vector<DustCloud>{}, {}};

  // --- mapping run -------------------------------------------------------------
  const SensorSpec mspec = scenario_sensor(config, config.mapping_sensor);
  const MotionConfig mmotion = motion_for(mspec);
  const auto legs = mapping_route(layout, 2.5);
  const Trajectory mtraj = make_trajectory(legs, mmotion, 0.0, stream_seed(config.seed, "mapping"));
  summary.mapping_length_m = mtraj.length();
  // Mapping frame: the first pose's position and heading, z up.
  const Pose first = mtraj.samples().front();
  const Eigen::Vector3d fx = first.orientation * Eigen::Vector3d::UnitX();
  const double psi = std::atan2(fx.y(), fx.x());
  Eigen::Isometry3d T_W_M = Eigen::Isometry3d::Identity();
  T_W_M.linear() = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_M.translation() = first.position;
  const Eigen::Isometry3d T_M_W = T_W_M.inverse();
  Similarity M_to_G;
  M_to_G.scale = grid.mine_to_grid.scale;
  M_to_G.yaw_rad = std::remainder(grid.mine_to_grid.yaw_rad + psi, 2 * M_PI);
  M_to_G.translation = grid.mine_to_grid.apply(T_W_M.translation());
  const Eigen::Vector3d map_origin(std::floor(M_to_G.translation.x() / 100.0) * 100.0,
                                   std::floor(M_to_G.translation.y() / 100.0) * 100.0, 0.0);

  std::vector<double> all_times = frame_times(mspec, mtraj);
  std::vector<double> map_times;
  std::vector<std::size_t> map_index;
  {
    Eigen::Vector3d last_p = Eigen::Vector3d::Constant(1e30);
    Eigen::Quaterniond last_q = Eigen::Quaterniond::Identity();
    for (std::size_t i = 0; i < all_times.size(); ++i) {
      const Pose p = mtraj.at(all_times[i]);
      if ((p.position - last_p).norm() >= config.map_frame_spacing_m ||
          last_q.angularDistance(p.orientation) > 0.5) {
        map_times.push_back(all_times[i]);
        map_index.push_back(i);
        last_p = p.position;
        last_q = p.orientation;
      }
    }
  }
  const FrameEffects mapping_fx{true, config.dust, false};
  detail::VoxelAccumulator map_acc(config.map_voxel_m);
  const std::vector<double>& run_times = config.mapping_raw ? all_times : map_times;
  if (config.mapping_raw) fs::create_directories(out / "map" / "frames");
  std::size_t next_map = 0;
  summary.rays += run_frames(
      world, mspec, mtraj, run_times, mapping_fx, stream_seed(config.seed, "mapping_frames"), T_M_W,
      config.threads,
      [&](std::size_t i, const SimFrame& f) {
        const std::size_t global = config.mapping_raw ? i : map_index[i];
        if (config.mapping_raw)
          io::write_cloud(out / "map" / "frames" / frame_name(global), f.raw, io::Format::pcd);
        const bool use =
            !config.mapping_raw || (next_map < map_index.size() && map_index[next_map] == global);
        if (!use) return;
        ++next_map;
        for (std::size_t j = 0; j < f.ref.size(); ++j)
          if (!excavated(T_W_M * f.ref[j]))
            map_acc.add(f.ref[j], f.raw.intensity[j], f.raw.classification[j], f.raw.time[j]);
      },
      progress, "mapping run");
  if (!headings.empty()) {  // the old faces, as the mapping run saw them
    Random face_rng(stream_seed(config.seed, "old_faces"));
    for (const auto& p : old_face_points(layout, headings, 0.5 * config.map_voxel_m, face_rng))
      map_acc.add(T_M_W * p, 0.4f, static_cast<std::uint8_t>(PointLabel::rock), 0.0);
  }
  if (config.mapping_raw) {
    std::ofstream t = detail::open_text(out / "map" / "times.txt");
    for (double x : all_times) t << fixed(x, 6) << '\n';
    detail::close_text(t, out / "map" / "times.txt");
    detail::write_imu(
        out / "map" / "imu.csv",
        simulate_imu(mtraj, ImuConfig{}, true, stream_seed(config.seed, "mapping_imu")));
  }
  if (progress) progress("map cloud", 0, 1);
  PointCloud map_mapping = map_acc.extract(Eigen::Vector3d::Zero());
  map_mapping.time.clear();
  PointCloud map_grid = map_mapping;
  map_grid.origin = map_origin;
  for (std::size_t i = 0; i < map_grid.size(); ++i)
    map_grid.points[i] =
        (M_to_G.apply(map_mapping.points[i].cast<double>()) - map_origin).cast<float>();
  map_grid.crs.epsg = grid.epsg;
  summary.map_points = map_mapping.size();
  io::WriteOptions las12;  // LAS 1.2, point format 0: what survey tools read everywhere
  las12.las_minor_version = 2;
  io::write_cloud(out / "map" / "map_mapping.las", map_mapping, io::Format::las, las12);
  io::write_cloud(out / "map" / "map_grid.las", map_grid, io::Format::las, las12);
  std::vector<Pose> mposes = resample(mtraj, config.trajectory_rate_hz, T_M_W);
  std::erase_if(mposes, [&](const Pose& p) { return excavated(T_W_M * p.position); });
  detail::write_tum(out / "map" / "trajectory_mapping.tum", mposes);
  {
    std::vector<Pose> gposes = mposes;
    const Eigen::Quaterniond qg(Eigen::AngleAxisd(M_to_G.yaw_rad, Eigen::Vector3d::UnitZ()));
    for (Pose& p : gposes) {
      p.position = M_to_G.apply(p.position);
      p.orientation = qg * p.orientation;
    }
    detail::write_tum(out / "map" / "trajectory_grid.tum", gposes, 4);
  }
  if (progress) progress("map cloud", 1, 1);

  // --- ground control points --------------------------------------------------------
  json gcp_json;
  {
    std::vector<std::pair<int, double>> spots;
    double total = 0;
    for (std::size_t i = 0; i < layout.drifts.size(); ++i) {
      const Drift& d = layout.drifts[i];
      if (d.in_map && d.type != SectionType::niche) total += usable_end(d, 3.0);
    }
    const double spacing = total / config.gcp_count;
    double carry = 0.5 * spacing;
    for (std::size_t i = 0; i < layout.drifts.size(); ++i) {
      const Drift& d = layout.drifts[i];
      if (!d.in_map || d.type == SectionType::niche) continue;
      const double end = usable_end(d, 3.0);
      double s = carry + (d.parent >= 0 ? 4.0 : 3.0);
      for (; s < end; s += spacing) spots.emplace_back(static_cast<int>(i), s);
      carry = std::max(0.0, s - end);
    }
    std::ofstream g = detail::open_text(out / "gcp.csv");
    g << "id,x,y,z,E,N,H\n";
    int n = 0;
    for (std::size_t k = 0; k < spots.size(); ++k) {
      const Drift& d = layout.drifts[spots[k].first];
      const PathPoint pp = point_at(d.centerline, spots[k].second);
      if (excavated(pp.position)) continue;  // surveyed before that rock was dug
      const Eigen::Vector3d side =
          Eigen::Vector3d(-pp.tangent.y(), pp.tangent.x(), 0).normalized() * (k % 2 ? -1.0 : 1.0);
      const Eigen::Vector3d o = pp.position + Eigen::Vector3d(0, 0, 1.6);
      const RayHit h = caster.cast(o.cast<float>(), side.cast<float>(), 0.1f, 10.0f);
      if (!h.hit) continue;
      const Eigen::Vector3d pm = T_M_W * (o + side * h.distance);
      const Eigen::Vector3d pg = M_to_G.apply(pm);
      char id[16];
      std::snprintf(id, sizeof id, "GCP%02d", ++n);
      const double e = rng.normal(0, config.gcp_sigma_m), nn = rng.normal(0, config.gcp_sigma_m),
                   hh = rng.normal(0, config.gcp_sigma_m);
      g << id << ',' << fixed(pm.x(), 4) << ',' << fixed(pm.y(), 4) << ',' << fixed(pm.z(), 4)
        << ',' << fixed(pg.x() + e, 4) << ',' << fixed(pg.y() + nn, 4) << ','
        << fixed(pg.z() + hh, 4) << '\n';
    }
    detail::close_text(g, out / "gcp.csv");
    gcp_json = {{"file", "gcp.csv"},
                {"count", n},
                {"columns", "id,x,y,z (mapping frame, exact),E,N,H (grid, with survey noise)"},
                {"survey_sigma_m", config.gcp_sigma_m}};
  }

  // --- sections --------------------------------------------------------------------
  const std::vector<Plan> plans = plan_sections(config, layout, headings, rng);
  json sections = json::array();
  for (std::size_t si = 0; si < plans.size(); ++si) {
    const Plan& plan = plans[si];
    const SensorSpec spec = scenario_sensor(config, plan.sensor);
    const Drift& d = layout.drifts[plan.drift];
    const std::vector<Eigen::Vector3d> path = sub_path(d, plan.from, plan.to);
    const std::uint64_t sseed = stream_seed(config.seed, "section", si);
    const Trajectory traj = make_trajectory({path}, motion_for(spec), 0.0, sseed);
    World sworld = world;
    Random srng(stream_seed(sseed, "extras"));
    if (config.dust) {
      DustCloud c;
      c.centre = point_at(path, 0.6 * plan.length).position +
                 Eigen::Vector3d(0, 0, srng.uniform(1.0, 2.5));
      c.radius_m = srng.uniform(1.0, 1.8);
      c.returns_per_m = srng.uniform(0.1, 0.3);
      sworld.dust.push_back(c);
    }
    if (config.movers) {
      // A person walking towards the scanner along the left wall.
      MovingObject person;
      const double dir = plan.to > plan.from ? 1.0 : -1.0;
      const double far = std::clamp(plan.to + dir * 10.0, 0.5, d.length() - 0.5);
      std::vector<Eigen::Vector3d> ppath = sub_path(d, far, plan.from);
      for (auto& p : ppath) {
        const PathPoint pp = point_at(d.centerline, project_onto(d.centerline, p));
        p += Eigen::Vector3d(-pp.tangent.y(), pp.tangent.x(), 0).normalized() * (1.3 * dir);
      }
      person.path = ppath;
      person.speed_mps = 1.1;
      sworld.movers.push_back(person);
      // A vehicle driving away ahead of the scanner, when the drift leaves room.
      const double v0 = plan.to + dir * 8.0, v1 = plan.to + dir * 60.0;
      const double c0 = std::clamp(v0, 3.0, usable_end(d, 3.5)),
                   c1 = std::clamp(v1, 3.0, usable_end(d, 3.5));
      if (std::abs(c1 - c0) > 10.0 && si % 2 == 0) {
        MovingObject car;
        car.shape = MovingObject::Shape::vehicle;
        car.path = sub_path(d, c0, c1);
        car.speed_mps = 3.0;
        sworld.movers.push_back(car);
      }
    }
    std::vector<double> times = frame_times(spec, traj);
    if (spec.kind == SensorKind::flash && config.flash_frame_stride > 1) {
      std::vector<double> kept;
      for (std::size_t i = 0; i < times.size();
           i += static_cast<std::size_t>(config.flash_frame_stride))
        kept.push_back(times[i]);
      times = kept;
    }
    const Eigen::Isometry3d T_W_S = traj.samples().front().isometry();  // scan frame = first pose
    const Eigen::Isometry3d T_S_W = T_W_S.inverse();
    const bool raw = config.raw_frames == "all" || config.raw_frames == plan.id;
    const fs::path dir = out / "sections" / plan.id;
    fs::create_directories(dir);
    if (raw) fs::create_directories(dir / "frames");
    detail::VoxelAccumulator acc(config.local_voxel_m);
    const FrameEffects sfx{true, config.dust, config.movers};
    summary.rays += run_frames(
        sworld, spec, traj, times, sfx, stream_seed(sseed, "frames"), T_S_W, config.threads,
        [&](std::size_t i, const SimFrame& f) {
          if (raw) io::write_cloud(dir / "frames" / frame_name(i), f.raw, io::Format::pcd);
          for (std::size_t j = 0; j < f.ref.size(); ++j)
            acc.add(f.ref[j], f.raw.intensity[j], f.raw.classification[j], f.raw.time[j]);
        },
        progress, "section " + plan.id);
    const PointCloud local = acc.extract(Eigen::Vector3d::Zero());
    const char* ext = spec.kind == SensorKind::spinning_multibeam ? "pcd"
                      : spec.kind == SensorKind::rotating_line    ? "las"
                                                                  : "ply";
    const std::string cloud_name = std::string("cloud.") + ext;
    io::WriteOptions wo;
    wo.ply_double = false;
    wo.pcd = io::PcdEncoding::binary_compressed;
    io::write_cloud(dir / cloud_name, local, wo);
    detail::write_tum(dir / "trajectory.tum", resample(traj, config.trajectory_rate_hz, T_S_W));
    if (raw) {
      std::ofstream t = detail::open_text(dir / "times.txt");
      for (double x : times) t << fixed(x, 6) << '\n';
      detail::close_text(t, dir / "times.txt");
      detail::write_imu(dir / "imu.csv", simulate_imu(traj, ImuConfig{}, true, sseed));
    }
    // Ground truth.
    const Eigen::Isometry3d T_M_S = T_M_W * T_W_S;
    Eigen::Matrix4d T_map_scan = Eigen::Matrix4d::Identity();
    T_map_scan.topLeftCorner<3, 3>() = M_to_G.rotation() * T_M_S.linear();
    T_map_scan.topRightCorner<3, 1>() = M_to_G.apply(T_M_S.translation()) - map_origin;
    Eigen::Matrix4d T_sim = T_map_scan;
    T_sim.topLeftCorner<3, 3>() *= M_to_G.scale;
    json mv = json::array();
    for (const auto& m : sworld.movers)
      mv.push_back({{"shape", m.shape == MovingObject::Shape::person ? "person" : "vehicle"},
                    {"speed_mps", m.speed_mps}});
    sections.push_back(
        {{"id", plan.id},
         {"sensor", plan.sensor},
         {"type", section_type_name(plan.type)},
         {"preset", config.preset},
         {"in_map", plan.in_map},
         {"drift", d.name},
         {"length_m", plan.length},
         {"duration_s", traj.end() - traj.start()},
         {"motion", spec.kind == SensorKind::spinning_multibeam ? "vehicle" : "walking"},
         {"cloud", "sections/" + plan.id + "/" + cloud_name},
         {"cloud_points", local.size()},
         {"cloud_voxel_m", config.local_voxel_m},
         {"trajectory", "sections/" + plan.id + "/trajectory.tum"},
         {"frames_dir", raw ? json("sections/" + plan.id + "/frames") : json(nullptr)},
         {"times", raw ? json("sections/" + plan.id + "/times.txt") : json(nullptr)},
         {"imu", raw ? json("sections/" + plan.id + "/imu.csv") : json(nullptr)},
         {"frames", times.size()},
         {"T_map_scan", matrix_json(T_map_scan)},
         {"T_map_scan_similarity", matrix_json(T_sim)},
         {"T_mapping_scan", matrix_json(T_M_S.matrix())},
         {"start_grid", vec_json(M_to_G.apply(T_M_S.translation()))},
         {"moving_objects", mv},
         {"dust_clouds", sworld.dust.size()}});
  }
  summary.sections = plans.size();

  // --- manifest --------------------------------------------------------------------
  json sensors_json = json::object();
  for (const auto& name : config.sensors) {
    const SensorSpec s = scenario_sensor(config, name);
    sensors_json[name] = {
        {"description", s.description},
        {"frame_rate_hz", s.frame_rate_hz},
        {"rays_per_second", rays_per_second(s)},
        {"min_range_m", s.min_range_m},
        {"max_range_m", s.max_range_m},
        {"range_sigma_m", s.range_sigma_m},
        {"dropout_probability", s.dropout_probability},
        {"frame_stride", s.kind == SensorKind::flash ? config.flash_frame_stride : 1}};
  }
  json manifest;
  manifest["format"] = "adit-sim-manifest";
  manifest["version"] = 1;
  manifest["generator"] = {{"command", "adit-map simulate"},
                           {"preset", config.preset},
                           {"seed", config.seed},
                           {"mesh_resolution_m", mesh_config.resolution_m},
                           {"triangles", mine.mesh.size()}};
  if (config.range_sigma_m > 0) manifest["generator"]["range_sigma_m"] = config.range_sigma_m;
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
      {"scale", M_to_G.scale},
      {"yaw_rad", M_to_G.yaw_rad},
      {"translation", vec_json(M_to_G.translation)},
      {"matrix", matrix_json(M_to_G.matrix())},
      {"definition", "grid = scale * Rz(yaw_rad) * mapping + translation"}};
  manifest["map_origin"] = vec_json(map_origin);
  manifest["map"] = {
      {"sensor", config.mapping_sensor},
      {"motion", "vehicle"},
      {"voxel_m", config.map_voxel_m},
      {"points", map_mapping.size()},
      {"frame_spacing_m", config.map_frame_spacing_m},
      {"frames_used", map_times.size()},
      {"frames_total", all_times.size()},
      {"route_length_m", summary.mapping_length_m},
      {"mapping", {{"cloud", "map/map_mapping.las"}, {"trajectory", "map/trajectory_mapping.tum"}}},
      {"grid",
       {{"cloud", "map/map_grid.las"},
        {"trajectory", "map/trajectory_grid.tum"},
        {"origin", vec_json(map_origin)}}},
      {"frames_dir", config.mapping_raw ? json("map/frames") : json(nullptr)},
      {"times", config.mapping_raw ? json("map/times.txt") : json(nullptr)},
      {"imu", config.mapping_raw ? json("map/imu.csv") : json(nullptr)}};
  if (!headings.empty()) {
    json faces = json::array();
    for (const auto& h : headings)
      faces.push_back(
          {{"drift", layout.drifts[h.drift].name},
           {"old_face_m", h.cut_m},
           {"advance_m", h.advance_m},
           {"old_face_map", vec_json(M_to_G.apply(T_M_W * h.face) - map_origin)},
           {"axis_map", vec_json(Eigen::AngleAxisd(M_to_G.yaw_rad, Eigen::Vector3d::UnitZ()) *
                                 (T_M_W.linear() * h.axis))}});
    manifest["map"]["predates_excavation"] = {
        {"advance_m", config.excavation_m},
        {"headings", faces},
        {"note",
         "the map holds each heading's old face and nothing past it; map sections are taken "
         "across the old faces, so part of each scan is rock the map never saw"}};
  }
  manifest["control_points"] = gcp_json;
  manifest["sensors"] = sensors_json;
  manifest["labels"] = {{"rock", static_cast<int>(PointLabel::rock)},
                        {"infrastructure", static_cast<int>(PointLabel::infrastructure)},
                        {"dust", static_cast<int>(PointLabel::dust)},
                        {"moving", static_cast<int>(PointLabel::moving)}};
  manifest["imu"] = {
      {"columns", "t,gx,gy,gz,ax,ay,az"},
      {"units", "s, rad/s, m/s^2 (specific force: +9.81 on z at rest), sensor frame"},
      {"rate_hz", mmotion.rate_hz}};
  manifest["sections"] = sections;
  summary.manifest = out / "manifest.json";
  std::ofstream m = detail::open_text(summary.manifest);
  m << manifest.dump(2) << '\n';
  detail::close_text(m, summary.manifest);
  return summary;
}

}  // namespace adit::sim
