// bench_slam [--presets a,b,...] [--seed N] [--work DIR] [--out FILE.json] [--sections]
// Generates each preset's scenario once into DIR/<preset> (VLP-16 mapping run with raw
// frames and IMU, one 30 m VLP-16 section), runs the front end with and without the IMU on
// the mapping run (and the section with --sections), and writes the figures as JSON.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "adit/io/tum.hpp"
#include "adit/sim/scenario.hpp"
#include "adit/slam/metrics.hpp"
#include "adit/slam/scan.hpp"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}

fs::path ensure_scenario(const fs::path& dir, const std::string& preset, std::uint64_t seed) {
  if (fs::exists(dir / "manifest.json")) return dir;
  adit::sim::ScenarioConfig c;
  c.preset = preset;
  c.seed = seed;
  c.sensors = {"vlp16"};
  c.lengths_m = {30};
  c.negative_sections = 0;
  c.mapping_raw = true;
  std::cerr << "generating " << preset << " into " << dir << "\n";
  adit::sim::generate_scenario(c, dir);
  return dir;
}

// Along-axis error over the longest degenerate stretch, % of its ground-truth length.
ordered_json stretch_figures(const adit::slam::ScanResult& r, const adit::Trajectory& truth) {
  ordered_json j = ordered_json::object();
  j["stretches"] = r.stretches.size();
  if (r.stretches.empty()) return j;
  const adit::slam::DegenerateStretch* best = &r.stretches.front();
  for (const auto& s : r.stretches)
    if (s.length_m > best->length_m) best = &s;
  const auto& f0 = r.frames[best->first_frame];
  const auto& f1 = r.frames[best->last_frame];
  const Eigen::Isometry3d g0 = adit::slam::interpolate(truth, f0.t),
                          g1 = adit::slam::interpolate(truth, f1.t);
  const Eigen::Vector3d dg = g1.translation() - g0.translation();
  // The estimate's displacement in the truth frame, anchored at the stretch start.
  const Eigen::Isometry3d anchor = g0 * f0.T_odom_sensor.inverse();
  const Eigen::Vector3d de =
      anchor.linear() * (f1.T_odom_sensor.translation() - f0.T_odom_sensor.translation());
  const Eigen::Vector3d axis = dg.normalized();
  j["longest_m"] = dg.norm();
  j["t0"] = best->t0;
  j["t1"] = best->t1;
  j["along_axis_error_m"] = (de - dg).dot(axis);
  j["along_axis_error_percent"] = std::abs((de - dg).dot(axis)) / dg.norm() * 100.0;
  j["cross_axis_error_m"] = ((de - dg) - (de - dg).dot(axis) * axis).norm();
  return j;
}

ordered_json run(const fs::path& frames, const fs::path& imu, const fs::path& truth_file) {
  adit::slam::ScanConfig cfg;
  const adit::slam::ScanResult r = adit::slam::run_scan(frames, imu, cfg);
  const adit::Trajectory truth = adit::io::read_tum(truth_file);
  const auto e = adit::slam::trajectory_errors(r.trajectory, truth, {10.0, 100.0});
  ordered_json j;
  j["imu"] = !imu.empty();
  j["frames"] = r.frames.size();
  j["length_m"] = e.length_m;
  j["frames_per_second"] = r.frames_per_second;
  j["ate_rmse_m"] = e.ate_rmse_m;
  j["ate_max_m"] = e.ate_max_m;
  j["final_error_m"] = e.final_error_m;
  for (const auto& s : e.segments) {
    const std::string k = "rte_" + std::to_string(static_cast<int>(s.length_m)) + "m";
    j[k + "_percent"] = s.mean_percent;
    j[k + "_max_percent"] = s.max_percent;
    j[k + "_segments"] = s.segments;
  }
  std::size_t degen = 0;
  for (const auto& f : r.frames) degen += f.degenerate ? 1 : 0;
  j["degenerate_frames"] = degen;
  j["degenerate"] = stretch_figures(r, truth);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> presets = {"regular_drift",     "curved_drift", "intersection",
                                      "irregular_ceiling", "railing_sump", "straight_featureless"};
  std::uint64_t seed = 1;
  fs::path work = fs::temp_directory_path() / "adit_bench_slam";
  fs::path out = "bench_slam.json";
  bool sections = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "bench_slam: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--presets")
      presets = split(next());
    else if (a == "--seed")
      seed = std::stoull(next());
    else if (a == "--work")
      work = next();
    else if (a == "--out")
      out = next();
    else if (a == "--sections")
      sections = true;
    else {
      std::cerr << "usage: bench_slam [--presets a,b] [--seed N] [--work DIR] [--out FILE] "
                   "[--sections]\n";
      return 2;
    }
  }
  ordered_json all;
  all["benchmark"] = "slam odometry";
  all["threads"] = 1;
  all["seed"] = seed;
  ordered_json results = ordered_json::array();
  for (const auto& p : presets) {
    const fs::path dir = ensure_scenario(work / p, p, seed);
    std::ifstream mf(dir / "manifest.json");
    const auto manifest = nlohmann::json::parse(mf);
    for (bool imu : {false, true}) {
      ordered_json j = run(dir / "map/frames", imu ? dir / "map/imu.csv" : fs::path(),
                           dir / "map/trajectory_mapping.tum");
      j["preset"] = p;
      j["run"] = "mapping";
      std::cerr << j.dump() << "\n";
      results.push_back(j);
    }
    if (!sections) continue;
    for (const auto& s : manifest["sections"]) {
      if (s["frames_dir"].is_null()) continue;
      for (bool imu : {false, true}) {
        ordered_json j = run(dir / s["frames_dir"].get<std::string>(),
                             imu ? dir / s["imu"].get<std::string>() : fs::path(),
                             dir / s["trajectory"].get<std::string>());
        j["preset"] = p;
        j["run"] = s["id"];
        std::cerr << j.dump() << "\n";
        results.push_back(j);
      }
    }
  }
  all["results"] = results;
  std::ofstream o(out);
  o << all.dump(2) << "\n";
  return o ? 0 : 1;
}
