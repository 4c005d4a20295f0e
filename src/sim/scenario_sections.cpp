// The sections of a scenario: where they go, and each simulated and written
// (scenario_steps.hpp).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "adit/io/write.hpp"
#include "adit/sim/imu.hpp"
#include "route.hpp"
#include "scenario_steps.hpp"
#include "text_out.hpp"
#include "voxel_accumulator.hpp"

namespace adit::sim::detail {
namespace {

namespace fs = std::filesystem;

// The section's world: the mine's, with a dust cloud along the section and people and
// vehicles moving through it.
World section_world(const Scene& s, const Plan& plan, const Drift& d,
                    const std::vector<Eigen::Vector3d>& path, std::size_t si, std::uint64_t sseed) {
  World sworld = s.world;
  Random srng(stream_seed(sseed, "extras"));
  if (s.config.dust) {
    DustCloud c;
    c.centre =
        point_at(path, 0.6 * plan.length).position + Eigen::Vector3d(0, 0, srng.uniform(1.0, 2.5));
    c.radius_m = srng.uniform(1.0, 1.8);
    c.returns_per_m = srng.uniform(0.1, 0.3);
    sworld.dust.push_back(c);
  }
  if (s.config.movers) {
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
  return sworld;
}

}  // namespace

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

json simulate_section(const Scene& s, const Plan& plan, std::size_t index,
                      ScenarioSummary& summary) {
  const SensorSpec spec = scenario_sensor(s.config, plan.sensor);
  const Drift& d = s.layout.drifts[plan.drift];
  const std::vector<Eigen::Vector3d> path = sub_path(d, plan.from, plan.to);
  const std::uint64_t sseed = stream_seed(s.config.seed, "section", index);
  const SimTrajectory traj = make_trajectory({path}, motion_for(spec), 0.0, sseed);
  const World sworld = section_world(s, plan, d, path, index, sseed);
  std::vector<double> times = frame_times(spec, traj);
  if (spec.kind == SensorKind::flash && s.config.flash_frame_stride > 1) {
    std::vector<double> kept;
    for (std::size_t i = 0; i < times.size();
         i += static_cast<std::size_t>(s.config.flash_frame_stride))
      kept.push_back(times[i]);
    times = kept;
  }
  const Eigen::Isometry3d T_W_S = traj.samples().front().isometry();  // scan frame = first pose
  const Eigen::Isometry3d T_S_W = T_W_S.inverse();
  const bool raw = s.config.raw_frames == "all" || s.config.raw_frames == plan.id;
  const fs::path dir = s.out / "sections" / plan.id;
  fs::create_directories(dir);
  if (raw) fs::create_directories(dir / "frames");
  VoxelAccumulator acc(s.config.local_voxel_m);
  const FrameEffects sfx{true, s.config.dust, s.config.movers};
  summary.rays += run_frames(
      sworld, spec, traj, times, sfx, stream_seed(sseed, "frames"), T_S_W, s.config.num_threads,
      [&](std::size_t i, const SimFrame& f) {
        if (raw) io::write_cloud(dir / "frames" / frame_name(i), f.raw, io::Format::pcd);
        for (std::size_t j = 0; j < f.ref.size(); ++j)
          acc.add(f.ref[j], f.raw.intensity[j], f.raw.classification[j], f.raw.time[j]);
      },
      s.progress, "section " + plan.id);
  const PointCloud local = acc.extract(Eigen::Vector3d::Zero());
  const char* ext = spec.kind == SensorKind::spinning_multibeam ? "pcd"
                    : spec.kind == SensorKind::rotating_line    ? "las"
                                                                : "ply";
  const std::string cloud_name = std::string("cloud.") + ext;
  io::WriteOptions wo;
  wo.ply_double = false;
  wo.pcd = io::PcdEncoding::binary_compressed;
  io::write_cloud(dir / cloud_name, local, wo);
  write_tum(dir / "trajectory.tum", resample(traj, s.config.trajectory_rate_hz, T_S_W));
  if (raw) {
    std::ofstream t = open_text(dir / "times.txt");
    for (double x : times) t << fixed(x, 6) << '\n';
    close_text(t, dir / "times.txt");
    write_imu(dir / "imu.csv", simulate_imu(traj, ImuConfig{}, true, sseed));
  }
  // Ground truth.
  const Eigen::Isometry3d T_M_S = s.frame.T_M_W * T_W_S;
  Eigen::Matrix4d T_map_scan = Eigen::Matrix4d::Identity();
  T_map_scan.topLeftCorner<3, 3>() = s.frame.M_to_G.rotation() * T_M_S.linear();
  T_map_scan.topRightCorner<3, 1>() =
      s.frame.M_to_G.apply(T_M_S.translation()) - s.frame.map_origin;
  Eigen::Matrix4d T_sim = T_map_scan;
  T_sim.topLeftCorner<3, 3>() *= s.frame.M_to_G.scale;
  json mv = json::array();
  for (const auto& m : sworld.movers)
    mv.push_back({{"shape", m.shape == MovingObject::Shape::person ? "person" : "vehicle"},
                  {"speed_mps", m.speed_mps}});
  return {{"id", plan.id},
          {"sensor", plan.sensor},
          {"type", section_type_name(plan.type)},
          {"preset", s.config.preset},
          {"in_map", plan.in_map},
          {"drift", d.name},
          {"length_m", plan.length},
          {"duration_s", traj.end() - traj.start()},
          {"motion", spec.kind == SensorKind::spinning_multibeam ? "vehicle" : "walking"},
          {"cloud", "sections/" + plan.id + "/" + cloud_name},
          {"cloud_points", local.size()},
          {"cloud_voxel_m", s.config.local_voxel_m},
          {"trajectory", "sections/" + plan.id + "/trajectory.tum"},
          {"frames_dir", raw ? json("sections/" + plan.id + "/frames") : json(nullptr)},
          {"times", raw ? json("sections/" + plan.id + "/times.txt") : json(nullptr)},
          {"imu", raw ? json("sections/" + plan.id + "/imu.csv") : json(nullptr)},
          {"frames", times.size()},
          {"T_map_scan", matrix_json(T_map_scan)},
          {"T_map_scan_similarity", matrix_json(T_sim)},
          {"T_mapping_scan", matrix_json(T_M_S.matrix())},
          {"start_grid", vec_json(s.frame.M_to_G.apply(T_M_S.translation()))},
          {"moving_objects", mv},
          {"dust_clouds", sworld.dust.size()}};
}

}  // namespace adit::sim::detail
