#include "adit/localize/localizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "adit/localize/grid_pose.hpp"
#include "adit/localize/localizer_config.hpp"
#include "adit/map/package.hpp"
#include "map_region.hpp"
#include "refinement.hpp"
#include "scan_preparation.hpp"

namespace adit::localize {

namespace {

// The map's surface as the package records it; a package packed before it did is measured
// now, on its own points (its voxels are coarser than the pack-time measurement's cells).
registration::SurfaceStats map_surface(const map::MapPackage& map, const LocalizerConfig& c) {
  const auto header = nlohmann::json::parse(map.header_json(), nullptr, false);
  if (!header.is_discarded() && header.contains("build") && header["build"].contains("surface")) {
    const auto& j = header["build"]["surface"];
    registration::SurfaceStats s;
    s.samples = j.value("samples", 0);
    s.spacing_m = j.value("spacing_m", 0.0);
    s.spacing_p90_m = j.value("spacing_p90_m", 0.0);
    s.radius_m = j.value("radius_m", 0.0);
    s.noise_samples = j.value("noise_samples", 0);
    s.noise_m = j.value("noise_m", 0.0);
    s.noise_p90_m = j.value("noise_p90_m", 0.0);
    s.residual_samples = j.value("residual_samples", 0);
    s.residual_m = j.value("residual_m", 0.0);
    if (s.residual_samples > 0 && std::isfinite(s.residual_m)) return s;
  }
  registration::SurfaceStats s = registration::measure_surface(map.point_index(), c.scan_surface);
  const registration::Points& points = map.point_index().points();
  const registration::Normals normals(map.normals().begin(), map.normals().end());
  registration::measure_residual(points, map.point_index(), normals, c.verification.search_radius,
                                 s, c.scan_surface);
  return s;
}

}  // namespace

struct Localizer::Impl {
  std::shared_ptr<const map::MapPackage> map;
  LocalizerConfig config;
  registration::Normals normals;  // copied once: the algorithms take std::vector
  OccupancyGrid occupancy;
  std::vector<DriftAxis> drift_places;  // see drift_search.hpp
  SurfaceCells drift_surface;           // coarse cells that count a candidate's hits
  SurfaceCells drift_planes;            // finer, whose planes settle the best candidates
  registration::SurfaceStats surface;   // the map's, as recorded at pack time

  // Candidates from the drift search at the places inside `region`, as coarse hypotheses.
  // With `rival_of`, only look-alikes of that fit.
  std::vector<registration::Hypothesis> drift_candidates(
      const detail::PreparedScan& q, const MapRegion& region, bool gravity_aligned,
      const std::optional<Eigen::Isometry3d>& rival_of) const {
    std::vector<DriftAxis> places;
    for (const auto& p : drift_places)
      if (region.contains(p.centre.cast<float>())) places.push_back(p);
    DriftQuery dq{q.coarse, q.coarse_normals, q.coarse_icp, q.centroid.cast<float>(), {}, {}};
    if (!q.origins.positions.empty()) dq.sensor = q.middle().cast<float>();
    dq.rival_of = rival_of;
    const DriftMap dm{places, map->point_index(), normals, drift_surface, drift_planes};
    std::vector<registration::Hypothesis> out;
    for (const auto& T : drift_hypotheses(dq, dm, gravity_aligned, config.drift_search)) {
      out.emplace_back();
      out.back().T_target_source = T;
    }
    return out;
  }

  // The package builds the FPFH index once at load; the Localizer only queries it.
  const registration::FeatureIndex& features() const { return map->feature_index(); }
  MapDescriptors descriptors() const {
    return {map->point_index(), map->features(), map->feature_valid(), map->feature_index()};
  }

  Impl(std::shared_ptr<const map::MapPackage> m, const LocalizerConfig& c)
      : map(std::move(m)),
        config(c),
        normals(map->normals().begin(), map->normals().end()),
        occupancy(map->point_index().points(), c.verification.free_space.voxel),
        surface(map_surface(*map, c)) {
    if (!config.drift_search.enabled) return;
    drift_places = localize::drift_places(map->point_index(), normals, config.drift_search);
    const auto& points = map->point_index().points();
    drift_surface = SurfaceCells(points, normals, config.drift_search.hit_voxel);
    drift_planes = SurfaceCells(points, normals, config.drift_search.settle_voxel);
  }
};

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Takes the map's build parameters when the package records them, so query features
// are computed at the map's scales.
void adopt_build_parameters(const map::MapPackage& map, LocalizerConfig& c) {
  const auto header = nlohmann::json::parse(map.header_json(), nullptr, false);
  if (header.is_discarded() || !header.contains("build")) return;
  const auto& b = header["build"];
  auto get = [&b](const char* section, const char* key, auto& value) {
    if (b.contains(section) && b[section].contains(key) && b[section][key].is_number())
      value = b[section][key].get<std::decay_t<decltype(value)>>();
  };
  get("downsample", "voxel_size", c.coarse.voxel_size);
  get("normals", "radius", c.coarse_normals.radius);
  get("normals", "max_neighbors", c.coarse_normals.max_neighbors);
  get("fpfh", "radius", c.fpfh.radius);
  get("fpfh", "max_neighbors", c.fpfh.max_neighbors);
}

double tilt_deg(const Eigen::Isometry3d& T) {
  const double c = std::clamp((T.linear() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

// The valid descriptors to match: all, or when there are more than `cap`, every k-th of them
// in the coarse cloud's cell order (so the subset stays spread over the scan).
std::vector<std::uint8_t> matched_subset(const std::vector<std::uint8_t>& valid, int cap) {
  const auto n = std::count(valid.begin(), valid.end(), std::uint8_t{1});
  if (cap <= 0 || n <= cap) return valid;
  std::vector<std::uint8_t> keep(valid.size(), 0);
  const double step = static_cast<double>(n) / cap;
  double next = 0;
  int seen = 0;
  for (std::size_t i = 0; i < valid.size(); ++i) {
    if (!valid[i]) continue;
    if (seen++ >= next) {
      keep[i] = 1;
      next += step;
    }
  }
  return keep;
}

// A look-alike place (a twin drift) may collect too few correspondences to survive beside
// the best one: a second RANSAC among the matches away from where `T_best` puts the scan,
// so that a competitor, if there is one, reaches the verdict.
std::vector<registration::Hypothesis> search_elsewhere(const detail::PreparedScan& q,
                                                       const registration::PointIndex& map,
                                                       const registration::Correspondences& matches,
                                                       const Eigen::Isometry3d& T_best,
                                                       const registration::RansacConfig& rc,
                                                       const LocalizerConfig& cfg) {
  const Eigen::Vector3d centre = T_best * q.centroid;
  const double r = q.radius + cfg.elsewhere_margin;
  registration::Correspondences elsewhere;
  for (const auto& c : matches)
    if ((map.points()[static_cast<std::size_t>(c.target)].cast<double>() - centre).squaredNorm() >
        r * r)
      elsewhere.push_back(c);
  registration::RansacConfig rc2 = rc;
  rc2.seed = rc.seed ^ 0x9e3779b97f4a7c15ull;
  rc2.num_hypotheses = cfg.elsewhere_hypotheses;
  rc2.min_iterations = static_cast<int>(rc.min_iterations * cfg.elsewhere_share);
  rc2.max_validations = std::max(1, static_cast<int>(rc.max_validations * cfg.elsewhere_share));
  return registration::ransac(q.coarse, map, elsewhere, rc2).hypotheses;
}

using detail::Refined;

// The widest band a call may use: max_band_cells of the map's cell, at least the configured.
double max_band(const LocalizerConfig& c, double base) {
  return std::max(base, c.max_band_cells * c.coarse.voxel_size);
}

// Sets the call's band; the fine ICP's robust kernel widens with it (both were calibrated
// together at the configured distance `base`).
void set_band(LocalizerConfig& c, double base, double kernel_base, double band) {
  c.verification.distance = band;
  if (base > 0) c.icp_fine_kernel_scale = kernel_base * band / base;
}

// The call's verification band from the measured residuals of scan and map.
Measured adopt_band(const registration::SurfaceStats& scan, const registration::SurfaceStats& map,
                    LocalizerConfig& c) {
  Measured m;
  m.scan_spacing_m = scan.spacing_m;
  m.scan_noise_m = scan.noise_m;
  m.map_noise_m = map.noise_m;
  m.scan_residual_m = scan.residual_m;
  m.map_residual_m = map.residual_m;
  m.fit_sigma_m = registration::fit_sigma(scan, map);
  const double base = c.verification.distance;
  double band = base;
  if (base > 0 && std::isfinite(m.fit_sigma_m) && m.fit_sigma_m > 0)
    band = std::clamp(c.band_sigmas * m.fit_sigma_m, base, max_band(c, base));
  set_band(c, base, c.icp_fine_kernel_scale, band);
  m.band_m = band;
  return m;
}

}  // namespace

Localizer::Localizer(std::shared_ptr<const map::MapPackage> map)
    : Localizer(std::move(map), LocalizerConfig{}) {}

Localizer::Localizer(std::shared_ptr<const map::MapPackage> map, const LocalizerConfig& config) {
  if (!map) throw std::invalid_argument("Localizer needs a map package");
  LocalizerConfig c = config;
  adopt_build_parameters(*map, c);
  impl_ = std::make_unique<Impl>(std::move(map), c);
}

Localizer::~Localizer() = default;
Localizer::Localizer(Localizer&&) noexcept = default;
Localizer& Localizer::operator=(Localizer&&) noexcept = default;

const map::MapPackage& Localizer::map() const {
  return *impl_->map;
}

LocalizationResult Localizer::localize(const PointCloud& scan, const Trajectory& trajectory,
                                       const LocalizeOptions& options) const {
  const auto start = Clock::now();
  // A gravity-aligned scan's ICPs hold its tilt, on fewer points (a copy: calls share nothing).
  LocalizerConfig call_config = impl_->config;
  if (options.gravity_aligned) {
    call_config.icp.tilt_sigma = call_config.gravity_tilt_sigma_deg * M_PI / 180.0;
    call_config.icp_max_points = call_config.gravity_icp_max_points;
  }
  if (scan.size() < static_cast<std::size_t>(call_config.min_points))
    throw UnusableInput("the scan has " + std::to_string(scan.size()) +
                        " usable points; at least " + std::to_string(call_config.min_points) +
                        " are needed");
  // 1. Query features, and the scan's surface measured as the map's was.
  const detail::PreparedScan q = detail::prepare_scan(scan, trajectory, call_config);
  const Measured measured = adopt_band(q.surface, impl_->surface, call_config);
  const LocalizerConfig& cfg = call_config;
  const map::MapPackage& map = *impl_->map;
  LocalizationResult r;
  r.map_version = map.version_hex();
  auto stage = [&r, t = Clock::now()](const char* name) mutable {
    r.timing.push_back({name, ms_since(t)});
    t = Clock::now();
  };
  auto out_of_time = [&] { return ms_since(start) > options.timeout_ms; };
  auto finish = [&](Reason reason, std::string detail) {
    r.localized = false;
    r.reason = reason;
    r.detail = std::move(detail);
    r.total_ms = ms_since(start);
    return r;
  };

  const MapRegion region = make_region(map, options, scan, trajectory);
  r.quality.measured = measured;
  stage("features");
  r.timing.back().ms = q.ms_fpfh;
  r.timing.insert(
      r.timing.end() - 1,
      {{"downsample", q.ms_downsample}, {"measure", q.ms_measure}, {"normals", q.ms_normals}});
  if (q.features.num_invalid == static_cast<int>(q.coarse.size()) || q.fine.size() < 20)
    throw UnusableInput("the scan has no surface structure to register (all " +
                        std::to_string(q.coarse.size()) + " voxels lack a normal)");

  // 2. Correspondences in feature space, restricted to the prior region.
  const auto& map_points = map.point_index().points();
  auto match = [&](const registration::MatchConfig& mc) {
    registration::Correspondences m = impl_->features().match(
        q.features.features, matched_subset(q.features.valid, cfg.max_matched_features), mc);
    if (region.restricted)
      std::erase_if(m, [&](const registration::Correspondence& c) {
        return !region.contains(map_points[static_cast<std::size_t>(c.target)]);
      });
    return m;
  };
  const registration::Correspondences matches = match(cfg.matching);
  stage("matching");
  if (out_of_time()) return finish(Reason::timeout, "timed out after feature matching");

  // 3. RANSAC: distinct coarse hypotheses.
  registration::RansacConfig rc = cfg.ransac;
  rc.model = options.gravity_aligned ? registration::RansacModel::gravity_4dof
                                     : registration::RansacModel::rigid_6dof;
  rc.seed = options.seed;
  if (options.gravity_aligned) rc.min_iterations = cfg.gravity_min_iterations;
  rc.num_hypotheses = std::max(rc.num_hypotheses, options.max_hypotheses);
  auto search = [&](const registration::Correspondences& m,
                    const registration::RansacConfig& with) {
    auto coarse = registration::ransac(q.coarse, map.point_index(), m, with);
    if (cfg.search_elsewhere && !coarse.hypotheses.empty()) {
      const auto more = search_elsewhere(q, map.point_index(), m,
                                         coarse.hypotheses.front().T_target_source, with, cfg);
      coarse.hypotheses.insert(coarse.hypotheses.end(), more.begin(), more.end());
    }
    return std::move(coarse.hypotheses);
  };
  const std::vector<registration::Hypothesis> hypotheses = search(matches, rc);
  stage("ransac");
  if (out_of_time()) return finish(Reason::timeout, "timed out after RANSAC");

  // 4. ICP on each, coarse to fine, and verification.
  const detail::MapSurface surface{map.point_index(), impl_->normals, impl_->occupancy};
  const detail::RefineHooks hooks{[&](const char* name) { stage(name); }, out_of_time};
  detail::Refinement first = detail::refine(q, hypotheses, surface, cfg, hooks);
  if (first.timed_out) return finish(Reason::timeout, "timed out after coarse ICP");
  std::vector<Refined> refined = std::move(first.candidates);

  // A levelled scan's true pose stays level through 6-DoF ICP; a hypothesis that tilts is a
  // wrong one and is dropped. Only when every candidate tilts was the claim itself false.
  auto drop_tilted = [&](std::vector<Refined>& v) {
    if (options.gravity_aligned)
      std::erase_if(v, [&](const Refined& x) {
        return tilt_deg(x.icp.T_target_source) > cfg.max_gravity_tilt_deg;
      });
  };
  if (options.gravity_aligned && !refined.empty()) {
    const double best_tilt = tilt_deg(refined.front().icp.T_target_source);
    drop_tilted(refined);
    if (refined.empty())
      throw UnusableInput(
          "gravity_aligned was claimed, but every fit tilts the scan (the best by " +
          std::to_string(best_tilt) +
          " deg): the scan's z axis is not up; send it without gravity_aligned");
  }

  // 5. Verdict.
  auto judge = [&] {
    VerdictInput vin;
    vin.drift_search = !refined.empty() && refined.front().from_drift_search;
    for (const auto& x : refined) vin.hypotheses.push_back(x.h);
    if (!refined.empty()) {
      vin.information = refined.front().icp.information;
      vin.sigma = std::max(refined.front().icp.inlier_rmse, 0.01);
    }
    vin.points_per_cell = q.points_per_cell;
    vin.verification_distance = cfg.verification.distance;
    vin.tolerance_m = options.tolerance_m;
    vin.tolerance_deg = options.tolerance_deg;
    return decide(vin, cfg.verdict);
  };
  Verdict verdict = judge();
  // More hypotheses, refined like the first and judged with them.
  auto consider = [&](const std::vector<registration::Hypothesis>& more, bool from_drift_search) {
    detail::Refinement extra =
        detail::refine(q, more, surface, cfg, {[](const char*) {}, out_of_time});
    drop_tilted(extra.candidates);
    for (auto& x : extra.candidates) x.from_drift_search = from_drift_search;
    detail::merge(refined, std::move(extra.candidates), q, surface, cfg);
    verdict = judge();
  };

  // Nothing found fits: the approximate FPFH search may have missed the scan's place (which
  // neighbours a query meets depends on the package's randomized kd-trees), or RANSAC its
  // few true matches. Match again, visiting more leaves, and sample more, before the drift
  // search.
  if (verdict.reason == Reason::no_overlap && cfg.rematch_checks_factor > 1 &&
      cfg.matching.checks > 0 && !out_of_time()) {
    registration::MatchConfig harder = cfg.matching;
    harder.checks *= cfg.rematch_checks_factor;
    registration::RansacConfig longer = rc;
    longer.min_iterations = static_cast<int>(std::min<long long>(
        std::numeric_limits<int>::max(),
        static_cast<long long>(rc.min_iterations) * std::max(1, cfg.rematch_iterations_factor)));
    longer.max_iterations = std::max(rc.max_iterations, longer.min_iterations);
    const auto again = search(match(harder), longer);
    stage("rematch");
    consider(again, false);
    stage("rematch_refine");
  }

  // Nothing found fits, or only weakly: the descriptors may have missed a plain drift, or
  // found a look-alike of it. Candidates placed along the map's drifts get the same
  // refinement and verdict.
  const bool weak = !refined.empty() && refined.front().h.score < cfg.drift_recheck_below;
  if ((verdict.reason == Reason::no_overlap || weak) && cfg.drift_search.enabled &&
      !impl_->drift_places.empty() && !out_of_time()) {
    std::optional<Eigen::Isometry3d> rival_of;
    if (verdict.reason != Reason::no_overlap) rival_of = refined.front().icp.T_target_source;
    const auto along = impl_->drift_candidates(q, region, options.gravity_aligned, rival_of);
    stage("drift_search");
    consider(along, true);
    stage("drift_refine");
  }
  // The clouds predict a true fit's residual scale; a map that bends or a mine that changed
  // spreads it wider, and such a fit is refused on the residual test even after the rematch
  // and the drift search. The band then widens to what the best candidate's residuals show (up to
  // the cap), every candidate is scored again in it, and the verdict is taken again.
  if (verdict.residuals_wide && cfg.widen_band) {
    const double seen = cfg.band_sigmas * refined.front().h.residual_sigma_m;
    r.quality.measured.band_seen_m = seen;
    const double base = impl_->config.verification.distance;
    const double widened = std::min(seen, max_band(cfg, base));
    if (std::isfinite(widened) && widened > cfg.verification.distance && base > 0) {
      set_band(call_config, base, impl_->config.icp_fine_kernel_scale, widened);
      r.quality.measured.band_m = cfg.verification.distance;
      detail::rescore(refined, q, surface, cfg);
      detail::merge(refined, {}, q, surface, cfg);
      verdict = judge();
    }
  }
  // Before a fit is called unique: where else does the map look like the place it found?
  // Each copy of that place is a precise competitor.
  if (verdict.localized && cfg.look_alikes.enabled && q.radius > 0 && !out_of_time()) {
    const Eigen::Isometry3d T = refined.front().icp.T_target_source;
    std::vector<registration::Hypothesis> copies;
    const double radius = std::min(q.radius, cfg.look_alikes.radius);
    for (const auto& c : look_alikes(impl_->descriptors(), T * q.middle(), radius, cfg.matching,
                                     cfg.ransac, cfg.look_alikes)) {
      copies.emplace_back();
      copies.back().T_target_source = c.T_map_map * T;
    }
    stage("look_alikes");
    if (!copies.empty()) {
      consider(copies, false);
      stage("look_alike_refine");
    }
  }
  r.localized = verdict.localized;
  r.reason = verdict.reason;
  r.detail = verdict.detail;
  r.ambiguity_ratio = verdict.ambiguity_ratio;

  // Poses are of the scan's own frame: undo the offset frame (p_offset = p_scan - origin).
  Eigen::Isometry3d T_offset_scan = Eigen::Isometry3d::Identity();
  T_offset_scan.translation() = -scan.origin;
  const int keep = std::min<int>(options.max_hypotheses, static_cast<int>(refined.size()));
  for (int i = 0; i < keep; ++i) {
    Hypothesis h = refined[static_cast<std::size_t>(i)].h;
    h.T_map_scan = h.T_map_scan * T_offset_scan;
    r.hypotheses.push_back(h);
  }
  if (!refined.empty()) {
    const auto& best = refined.front();
    r.T_map_scan = best.icp.T_target_source * T_offset_scan;
    r.pose_grid = to_grid_pose(r.T_map_scan, map.origin(), map.crs());
    r.quality.inlier_rmse_m = best.h.inlier_rmse_m;
    r.quality.fitness = best.h.fitness;
    r.quality.inliers = best.h.inliers;
    r.quality.covariance = verdict.covariance;
    r.quality.degenerate_directions = verdict.degenerate_directions;
    for (const auto& p : trajectory.poses) {
      TimedPose tp;
      tp.t = p.t;
      tp.T_map_sensor = r.T_map_scan * p.T;
      tp.grid = to_grid_pose(tp.T_map_sensor, map.origin(), map.crs());
      r.trajectory.push_back(tp);
    }
    if (!r.trajectory.empty()) r.latest = r.trajectory.back();
  }
  stage("verdict");
  r.total_ms = ms_since(start);
  return r;
}

}  // namespace adit::localize
