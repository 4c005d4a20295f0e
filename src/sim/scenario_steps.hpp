#pragma once
// The steps of generate_scenario (private to the simulator): what they share (the mine, the
// mapping run's frame, the output folder) and the helpers that run a sensor along a path.

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "adit/sim/grid.hpp"
#include "adit/sim/scan.hpp"
#include "adit/sim/scenario.hpp"
#include "excavation.hpp"

namespace adit::sim::detail {

using json = nlohmann::ordered_json;

json matrix_json(const Eigen::Matrix4d& M);
json vec_json(const Eigen::Vector3d& v);

/// Where the mapping run's frame M sits: in the mine (world) frame W, in the grid G, and the
/// map's double-precision origin in the grid.
struct MappingFrame {
  Eigen::Isometry3d T_W_M = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_M_W = Eigen::Isometry3d::Identity();
  Similarity M_to_G;
  Eigen::Vector3d map_origin = Eigen::Vector3d::Zero();
  int epsg = 0;  ///< the grid's
};

/// What every step reads.
struct Scene {
  const ScenarioConfig& config;
  const std::filesystem::path& out;
  const ProgressFn& progress;
  const MineLayout& layout;
  const std::vector<ExcavatedHeading>& headings;
  const RayCaster& caster;
  const World& world;
  MappingFrame frame;
  /// Rock dug after the mapping run (mine frame): not in the map.
  bool excavated(const Eigen::Vector3d& p_mine) const {
    return !headings.empty() && excavated_after_map(layout, headings, p_mine);
  }
};

/// A planned section: which sensor, where along which drift, and whether the map has it.
struct Plan {
  std::string id, sensor;
  double length = 0;
  int drift = 0;
  double from = 0, to = 0;
  SectionType type = SectionType::regular_drift;
  bool in_map = true;
};

/// What the mapping run leaves for the manifest.
struct MapRun {
  std::size_t points = 0, frames_used = 0, frames_total = 0;
  double imu_rate_hz = 0;
};

SensorSpec scenario_sensor(const ScenarioConfig& c, const std::string& name);
MotionConfig motion_for(const SensorSpec& s);
std::string frame_name(std::size_t i);
/// The trajectory at `rate` Hz, each pose moved by T.
std::vector<Pose> resample(const SimTrajectory& traj, double rate, const Eigen::Isometry3d& T);

/// The mapping run's frames, accumulated into the map (map/ folder: clouds in the mapping and
/// the grid frame, trajectories, and with mapping_raw the raw frames, times and IMU).
MapRun simulate_mapping_run(const Scene& s, const SimTrajectory& mtraj, ScenarioSummary& summary);
/// gcp.csv: control points on the walls of in-map drifts; its manifest entry.
json write_control_points(const Scene& s, Random& rng);
/// The sections' plans: in-map sections per sensor and length, then the negatives.
std::vector<Plan> plan_sections(const ScenarioConfig& c, const MineLayout& layout,
                                const std::vector<ExcavatedHeading>& headings, Random& rng);
/// One section simulated and written (sections/ID/); its manifest entry.
json simulate_section(const Scene& s, const Plan& plan, std::size_t index,
                      ScenarioSummary& summary);

struct SimFrame {
  PointCloud raw;                    // sensor frame at each point's time
  std::vector<Eigen::Vector3d> ref;  // points in the reference frame (deskewed, exact poses)
};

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

/// Simulates `times` in chunks; `consume(index, frame)` runs on the calling thread in order.
/// Returns the rays cast.
template <class Consume>
std::size_t run_frames(const World& world, const SensorSpec& spec, const SimTrajectory& traj,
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

}  // namespace adit::sim::detail
