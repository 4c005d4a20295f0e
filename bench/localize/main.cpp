// adit-bench-localize --map MAP.adm --manifest manifest.json --out RESULT.json [options]
//
// Loads one map package, reads a scenario manifest (adit-map simulate's, or a hand-written
// one with the same keys: map_origin, sensors, sections[id, cloud, trajectory, in_map,
// T_map_scan]), localizes the listed sections and writes one JSON: per section the
// verdict, the errors of the answer and of every hypothesis against the ground truth
// (computed in grid coordinates: the manifest's map frame is grid minus its map_origin,
// the package's is grid minus its own origin), per-stage and total milliseconds, and the
// peak resident memory; plus the map's load time.
//
// Degraded inputs are made here, from the same section, deterministically per seed:
// --set NAME=VALUE changes a Localizer setting (docs/configuration.md), for calibration runs.
// --noise-factor F adds isotropic Gaussian noise so that the total range noise is F times
// the sensor's (sigma_add = sigma * sqrt(F^2 - 1)); --outliers P adds uniform points in
// the scan's bounding box so that a share P of the result are outliers. --gravity-aligned
// levels each scan by its true roll and pitch first, give or take an IMU's levelling error
// (--level-error-deg, sigma per horizontal axis; see level_scan).
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "../common/pose_json.hpp"
#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"
#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "adit/localize/settings.hpp"
#include "adit/localize/verdict.hpp"
#include "adit/map/package.hpp"
#include "adit/ms_since.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using adit::bench::matrix_pose;
using adit::bench::pose_json;

struct Options {
  std::string map, manifest, out, label;
  std::vector<std::string> sections;  ///< ids; empty = all
  bool gravity_aligned = false;
  double prior_radius_m = 0;  ///< 0: no prior
  double prior_offset_m = 0;  ///< prior centre displaced horizontally from the truth
  std::uint64_t seed = 1;
  double noise_factor = 1;
  double outliers = 0;
  double level_error_deg = 0.1;  ///< sigma per axis of the levelling's tilt error
  double success_t_m = 0.3, success_r_deg = 2.0;
  std::vector<std::string> overrides;  ///< --set NAME=VALUE, applied to the LocalizerConfig
};

using Clock = std::chrono::steady_clock;
using adit::ms_since;

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

struct PoseError {
  double t_m = 0, r_deg = 0;
};

// Both poses of the scan frame in grid coordinates (translations by their origins).
PoseError pose_error(const Eigen::Isometry3d& T_grid_truth, const Eigen::Isometry3d& T_grid_est) {
  PoseError e;
  e.t_m = (T_grid_est.translation() - T_grid_truth.translation()).norm();
  const Eigen::Matrix3d dR = T_grid_truth.linear().transpose() * T_grid_est.linear();
  e.r_deg = Eigen::AngleAxisd(dR).angle() * 180.0 / std::numbers::pi;
  return e;
}

Eigen::Isometry3d in_grid(const Eigen::Isometry3d& T_map_scan, const Eigen::Vector3d& origin) {
  Eigen::Isometry3d T = T_map_scan;
  T.translation() += origin;
  return T;
}

void degrade(adit::PointCloud& scan, double sigma_m, const Options& o, std::uint64_t seed) {
  if (o.noise_factor <= 1 && o.outliers <= 0) return;
  std::mt19937_64 rng(seed);
  const std::size_t n = scan.points.size();
  if (o.noise_factor > 1) {
    std::normal_distribution<float> g(
        0.f, static_cast<float>(sigma_m * std::sqrt(o.noise_factor * o.noise_factor - 1)));
    for (auto& p : scan.points) p += Eigen::Vector3f(g(rng), g(rng), g(rng));
  }
  if (o.outliers > 0 && n > 0) {
    Eigen::Vector3f lo = scan.points[0], hi = scan.points[0];
    for (const auto& p : scan.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const auto extra = static_cast<std::size_t>(std::llround(o.outliers / (1 - o.outliers) * n));
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (std::size_t i = 0; i < extra; ++i)
      scan.points.push_back(lo + Eigen::Vector3f(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo));
  }
  // Attributes no longer line up with the points: drop them.
  scan.intensity.clear();
  scan.time.clear();
  scan.ring.clear();
  scan.classification.clear();
}

// Sanity of the ground truth itself: the share of (up to 5000) scan points that the true
// pose puts within 0.1 m of the map's surface (point-to-plane, nearest map point within
// 0.75 m). High for in-map sections, low for negatives.
struct TruthFit {
  double support = 0;  ///< share of sampled points within 0.1 m of the map's planes
  double sigma_m = 0;  ///< robust sigma (1.4826 median |r|) of residuals under 0.5 m
};

// How the scan fits the map at its true pose (as verification measures it).
TruthFit truth_fit(const adit::PointCloud& scan, const Eigen::Isometry3d& T_grid_truth,
                   const adit::map::MapPackage& pkg) {
  TruthFit f;
  if (scan.empty()) return f;
  const std::size_t step = std::max<std::size_t>(1, scan.size() / 5000);
  std::size_t n = 0, ok = 0;
  std::vector<double> r;
  for (std::size_t i = 0; i < scan.size(); i += step, ++n) {
    const Eigen::Vector3d g = T_grid_truth * scan.absolute(i);
    const Eigen::Vector3f q = (g - pkg.origin()).cast<float>();
    const auto nb = pkg.point_index().nearest(q, 0.75f);
    if (!nb.found()) continue;
    const auto k = static_cast<std::size_t>(nb.index);
    const double d = std::abs(pkg.normals()[k].dot(q - pkg.points()[k]));
    if (d < 0.1) ++ok;
    if (d < 0.5) r.push_back(d);
  }
  f.support = n ? static_cast<double>(ok) / static_cast<double>(n) : 0.0;
  if (!r.empty()) {
    std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
    f.sigma_m = 1.4826 * r[r.size() / 2];
  }
  return f;
}

// A gravity-aligned claim means the scan's z is up. A sensor whose scan frame is pitched
// (the iPad's first pose) would level its cloud with its IMU's gravity before sending it;
// here the tilt is taken from the ground truth: R_truth = Rz(yaw) * R_tilt, and the scan,
// its trajectory and the truth are rotated by E * R_tilt, E a small random tilt (sigma
// `error_deg` about each horizontal axis, seeded), since no IMU levels exactly. Returns
// the tilt removed and the levelling error left, degrees.
std::pair<double, double> level_scan(adit::PointCloud& scan, adit::Trajectory& traj,
                                     Eigen::Isometry3d& T_grid_truth, double error_deg,
                                     std::uint64_t seed) {
  const Eigen::Matrix3d R = T_grid_truth.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Eigen::Matrix3d R_tilt = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * R;
  const double tilt = Eigen::AngleAxisd(R_tilt).angle() * 180.0 / std::numbers::pi;
  std::mt19937_64 rng(seed ^ 0x1e7e1ULL);
  std::normal_distribution<double> g(0.0, error_deg * std::numbers::pi / 180.0);
  const Eigen::Vector3d e(g(rng), g(rng), 0.0);
  const Eigen::Matrix3d E = e.norm() > 0
                                ? Eigen::AngleAxisd(e.norm(), e.normalized()).toRotationMatrix()
                                : Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d L = E * R_tilt;
  const Eigen::Matrix3f Lf = L.cast<float>();
  const Eigen::Vector3d new_origin = L * scan.origin;
  for (auto& p : scan.points) p = Lf * p;
  scan.origin = new_origin;
  Eigen::Isometry3d T_level = Eigen::Isometry3d::Identity();
  T_level.linear() = L;
  for (auto& pose : traj.poses) pose.T = T_level * pose.T;
  T_grid_truth = T_grid_truth * T_level.inverse();
  return {tilt, e.norm() * 180.0 / std::numbers::pi};
}

json run_section(const adit::localize::Localizer& loc, const json& sec, const json& manifest,
                 const fs::path& root, const Eigen::Vector3d& sim_origin,
                 const Eigen::Vector3d& pkg_origin, const Options& o) {
  json r;
  const std::string id = sec.at("id").get<std::string>();
  r["id"] = id;
  for (const char* k : {"sensor", "type", "preset", "drift", "length_m", "in_map", "motion"})
    if (sec.contains(k)) r[k] = sec[k];
  const bool in_map = sec.value("in_map", true);
  Eigen::Isometry3d T_grid_truth = in_grid(matrix_pose(sec.at("T_map_scan")), sim_origin);
  r["truth_grid"] = {T_grid_truth.translation().x(), T_grid_truth.translation().y(),
                     T_grid_truth.translation().z()};

  const auto t_read = Clock::now();
  adit::PointCloud scan = adit::io::read_cloud(root / sec.at("cloud").get<std::string>()).cloud;
  adit::Trajectory traj;
  if (sec.contains("trajectory") && sec["trajectory"].is_string())
    traj = adit::io::read_tum(root / sec["trajectory"].get<std::string>());
  const std::uint64_t sec_seed = o.seed * 1000003u + std::hash<std::string>{}(id);
  double sigma = 0;
  if (manifest.contains("sensors") && sec.contains("sensor") &&
      manifest["sensors"].contains(sec["sensor"].get<std::string>()))
    sigma = manifest["sensors"][sec["sensor"].get<std::string>()].value("range_sigma_m", 0.0);
  degrade(scan, sigma, o, sec_seed);
  const TruthFit truth = truth_fit(scan, T_grid_truth, loc.map());  // of the scan as sent
  r["truth_support"] = truth.support;
  r["truth_sigma_m"] = truth.sigma_m;
  r["leveled_deg"] = 0.0;
  r["level_error_deg"] = 0.0;
  if (o.gravity_aligned) {
    // Seeded by the scenario too: section ids repeat from one scenario to the next.
    const std::string scenario = manifest.contains("generator")
                                     ? manifest["generator"].value("preset", "") + "_s" +
                                           std::to_string(manifest["generator"].value("seed", 0))
                                     : "";
    const std::uint64_t level_seed = sec_seed ^ (std::hash<std::string>{}(scenario)*31u);
    const auto [tilt, error] = level_scan(scan, traj, T_grid_truth, o.level_error_deg, level_seed);
    r["leveled_deg"] = tilt;
    r["level_error_deg"] = error;
  }
  r["read_ms"] = ms_since(t_read);
  r["scan_points"] = scan.size();
  r["trajectory_poses"] = traj.size();

  adit::localize::LocalizeOptions lo;
  lo.gravity_aligned = o.gravity_aligned;
  lo.seed = o.seed;
  if (o.prior_radius_m > 0) {
    adit::localize::Prior p;
    std::mt19937_64 rng(sec_seed + 7);
    const double a = std::uniform_real_distribution<double>(0, 2 * std::numbers::pi)(rng);
    p.grid = T_grid_truth.translation() +
             o.prior_offset_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    p.radius_m = o.prior_radius_m;
    lo.prior = p;
    r["prior_grid"] = {p.grid.x(), p.grid.y(), p.grid.z()};
  }

  const auto t0 = Clock::now();
  try {
    const adit::localize::LocalizationResult res = loc.localize(scan, traj, lo);
    r["wall_ms"] = ms_since(t0);
    r["error"] = nullptr;
    r["localized"] = res.localized;
    r["reason"] = std::string(adit::localize::reason_name(res.reason));
    r["detail"] = res.detail;
    r["ambiguity_ratio"] = res.ambiguity_ratio;
    r["total_ms"] = res.total_ms;
    json stages = json::object();
    for (const auto& s : res.timing) stages[s.stage] = s.ms;
    r["stages_ms"] = stages;
    r["inlier_rmse_m"] = res.quality.inlier_rmse_m;
    const auto& m = res.quality.measured;
    r["measured"] = {{"scan_spacing_m", m.scan_spacing_m},
                     {"scan_noise_m", m.scan_noise_m},
                     {"map_noise_m", m.map_noise_m},
                     {"fit_sigma_m", m.fit_sigma_m},
                     {"scan_residual_m", m.scan_residual_m},
                     {"map_residual_m", m.map_residual_m},
                     {"band_m", m.band_m},
                     {"band_seen_m", m.band_seen_m}};
    r["fitness"] = res.quality.fitness;
    r["inliers"] = res.quality.inliers;
    r["degenerate_directions"] = res.quality.degenerate_directions;
    // Largest 1-sigma of the reported covariance, translation (m) and rotation (deg).
    const Eigen::Matrix<double, 6, 6>& C = res.quality.covariance;
    r["sigma_t_m"] = adit::localize::largest_sigma(C.topLeftCorner<3, 3>());
    r["sigma_r_deg"] =
        adit::localize::largest_sigma(C.bottomRightCorner<3, 3>()) * 180.0 / std::numbers::pi;
    json hyps = json::array();
    int first_correct = -1;
    for (std::size_t i = 0; i < res.hypotheses.size(); ++i) {
      const auto& h = res.hypotheses[i];
      const PoseError e = pose_error(T_grid_truth, in_grid(h.T_map_scan, pkg_origin));
      const bool ok = in_map && e.t_m < o.success_t_m && e.r_deg < o.success_r_deg;
      if (ok && first_correct < 0) first_correct = static_cast<int>(i);
      hyps.push_back({{"t_err_m", e.t_m},
                      {"r_err_deg", e.r_deg},
                      {"score", h.score},
                      {"fitness", h.fitness},
                      {"inlier_rmse_m", h.inlier_rmse_m},
                      {"inliers", h.inliers},
                      {"free_space_violation", h.free_space_violation},
                      {"residual_sigma_m", h.residual_sigma_m}});
    }
    r["hypotheses"] = hyps;
    r["first_correct_hypothesis"] = first_correct;
    r["has_estimate"] = !res.hypotheses.empty();
    if (!res.hypotheses.empty()) {
      const Eigen::Isometry3d T_grid_est = in_grid(res.T_map_scan, pkg_origin);
      const PoseError e = pose_error(T_grid_truth, T_grid_est);
      r["t_err_m"] = e.t_m;
      r["r_err_deg"] = e.r_deg;
      r["estimate_grid"] = {T_grid_est.translation().x(), T_grid_est.translation().y(),
                            T_grid_est.translation().z()};
      r["T_map_scan_estimate"] = pose_json(res.T_map_scan);
    } else {
      r["t_err_m"] = nullptr;
      r["r_err_deg"] = nullptr;
    }
  } catch (const std::exception& e) {
    // UnusableInput and the like: the Localizer refused the request. Counted, not hidden.
    r["wall_ms"] = ms_since(t0);
    r["error"] = e.what();
    r["localized"] = false;
    r["reason"] = "refused";
    r["detail"] = e.what();
    r["has_estimate"] = false;
    r["ambiguity_ratio"] = nullptr;
    r["inlier_rmse_m"] = nullptr;
    r["fitness"] = nullptr;
    r["t_err_m"] = nullptr;
    r["r_err_deg"] = nullptr;
    r["hypotheses"] = json::array();
    r["first_correct_hypothesis"] = -1;
    r["stages_ms"] = json::object();
    r["total_ms"] = r["wall_ms"];
  }
  r["peak_rss_mb"] = peak_rss_mb();
  return r;
}

int run(const Options& o) {
  std::ifstream in(o.manifest);
  if (!in) throw std::runtime_error(o.manifest + ": cannot open");
  json manifest;
  try {
    manifest = json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(o.manifest + ": not JSON: " + e.what());
  }
  const fs::path root = fs::path(o.manifest).parent_path();
  Eigen::Vector3d sim_origin = Eigen::Vector3d::Zero();
  if (manifest.contains("map_origin"))
    for (int i = 0; i < 3; ++i) sim_origin[i] = manifest["map_origin"][static_cast<std::size_t>(i)];

  adit::localize::LocalizerConfig config;  // a bad --set fails before the map loads
  for (const auto& a : o.overrides) adit::localize::apply_assignment(config, a);
  const double rss0 = peak_rss_mb();
  const auto t_load = Clock::now();
  auto pkg = std::make_shared<const adit::map::MapPackage>(o.map);
  const double package_ms = ms_since(t_load);
  const adit::localize::Localizer loc(pkg, config);
  const double load_ms = ms_since(t_load);

  json out;
  out["tool"] = "adit-bench-localize";
  out["label"] = o.label;
  out["overrides"] = o.overrides;
  out["map"] = {{"path", fs::absolute(o.map).string()},
                {"version", pkg->version_hex()},
                {"points", pkg->size()},
                {"file_bytes", pkg->file_size()},
                {"package_load_ms", package_ms},
                {"load_ms", load_ms},
                {"rss_before_mb", rss0},
                {"peak_rss_after_load_mb", peak_rss_mb()}};
  out["manifest"] = fs::absolute(o.manifest).string();
  out["options"] = {{"gravity_aligned", o.gravity_aligned}, {"prior_radius_m", o.prior_radius_m},
                    {"prior_offset_m", o.prior_offset_m},   {"seed", o.seed},
                    {"noise_factor", o.noise_factor},       {"outliers", o.outliers},
                    {"level_error_deg", o.level_error_deg}};
  json results = json::array();
  for (const auto& sec : manifest.at("sections")) {
    const std::string id = sec.at("id").get<std::string>();
    if (!o.sections.empty() &&
        std::find(o.sections.begin(), o.sections.end(), id) == o.sections.end())
      continue;
    json r = run_section(loc, sec, manifest, root, sim_origin, pkg->origin(), o);
    std::cerr << "  " << id << ": "
              << (r["localized"].get<bool>() ? "localized" : r["reason"].get<std::string>());
    if (!r["t_err_m"].is_null())
      std::cerr << ", error " << r["t_err_m"].get<double>() << " m " << r["r_err_deg"].get<double>()
                << " deg";
    std::cerr << ", " << r["total_ms"].get<double>() << " ms\n";
    results.push_back(std::move(r));
  }
  out["sections"] = results;
  out["peak_rss_mb"] = peak_rss_mb();
  const fs::path tmp = o.out + ".part";
  {
    std::ofstream f(tmp);
    f << out.dump(1) << '\n';
    if (!f) throw std::runtime_error(o.out + ": cannot write");
  }
  fs::rename(tmp, o.out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Localize a scenario's sections against a map package; write JSON results"};
  app.add_option("--map", o.map, "map package (.adm)")->required()->check(CLI::ExistingFile);
  app.add_option("--manifest", o.manifest, "scenario manifest.json")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", o.out, "results JSON to write")->required();
  app.add_option("--label", o.label, "free text stored in the results");
  app.add_option("--sections", o.sections, "section ids (default: all)")->delimiter(',');
  app.add_flag("--gravity-aligned", o.gravity_aligned, "claim the scans' z is up (4-DoF search)");
  app.add_option("--prior-radius", o.prior_radius_m,
                 "prior sphere radius around the truth, m (0: none)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--prior-offset", o.prior_offset_m, "prior centre displaced from the truth, m")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--seed", o.seed, "Localizer and degradation seed")->capture_default_str();
  app.add_option("--level-error-deg", o.level_error_deg,
                 "with --gravity-aligned: sigma of the levelling's tilt error per axis, deg")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--noise-factor", o.noise_factor, "total range noise / sensor's (>= 1)")
      ->check(CLI::Range(1.0, 100.0));
  app.add_option("--outliers", o.outliers, "share of uniform outlier points added")
      ->check(CLI::Range(0.0, 0.9));
  app.add_option("--set", o.overrides,
                 "NAME=VALUE: change one Localizer setting for this run (repeatable; the names "
                 "of docs/configuration.md, lists comma-separated), e.g. --set "
                 "fine_score_ratio=0 --set turn_probe_m=");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "adit-bench-localize: " << e.what() << '\n';
    return 1;
  }
}
