#include "localize_call.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "adit/io/coordinate_limits.hpp"
#include "adit/localize/grid_pose.hpp"
#include "adit/localize/turn_probe.hpp"
#include "adit/ms_since.hpp"
#include "band.hpp"
#include "pose_search.hpp"

namespace adit::localize::detail {
namespace {

double tilt_deg(const Eigen::Isometry3d& T) {
  const double c = std::clamp((T.linear() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

// A gravity-aligned scan's ICPs hold its tilt, on fewer points.
LocalizerConfig call_config(const LocalizerConfig& c, const LocalizeOptions& o) {
  LocalizerConfig out = c;
  if (o.gravity_aligned) {
    out.icp.tilt_sigma = out.gravity_tilt_sigma_deg * M_PI / 180.0;
    out.icp_max_points = out.gravity_icp_max_points;
  }
  return out;
}

const PointCloud& usable(const PointCloud& scan, const Trajectory& trajectory,
                         const LocalizerConfig& c) {
  if (scan.size() < static_cast<std::size_t>(c.min_points))
    throw UnusableInput("the scan has " + std::to_string(scan.size()) +
                        " usable points; at least " + std::to_string(c.min_points) + " are needed");
  for (std::size_t i = 0; i < trajectory.poses.size(); ++i) {
    const Eigen::Vector3d d = trajectory.poses[i].T.translation() - scan.origin;
    if (!(d.cwiseAbs().maxCoeff() <= io::kMaxReach))
      throw UnusableInput("trajectory pose " + std::to_string(i) + " lies " +
                          std::to_string(d.norm()) +
                          " m from the scan: the trajectory must give T_scan_sensor, in the "
                          "scan's own frame");
  }
  return scan;
}

}  // namespace

LocalizeCall::LocalizeCall(const Localizer::Impl& map, const PointCloud& scan,
                           const Trajectory& trajectory, const LocalizeOptions& options)
    : map_(map),
      scan_(scan),
      trajectory_(trajectory),
      options_(options),
      start_(Clock::now()),
      cfg_(call_config(map.config, options)),
      q_(prepare_scan(usable(scan, trajectory, cfg_), trajectory, cfg_)),
      region_(make_region(*map.map, options, scan, trajectory)),
      surface_{map.map->point_index(), map.normals, map.occupancy} {
  r_.map_version = map.map->version_hex();
  r_.quality.measured = adopt_band(q_.surface, map.surface, cfg_);
  lap_ = Clock::now();
  r_.timing = {{"downsample", q_.ms_downsample},
               {"measure", q_.ms_measure},
               {"normals", q_.ms_normals},
               {"features", q_.ms_fpfh}};
  if (q_.features.num_invalid == static_cast<int>(q_.coarse.size()) || q_.fine.size() < 20)
    throw UnusableInput("the scan has no surface structure to register (all " +
                        std::to_string(q_.coarse.size()) + " voxels lack a normal)");
}

LocalizationResult LocalizeCall::run() {
  if (!search()) return r_;
  verdict_ = judge();
  if (nothing_fits()) rematch();
  if (nothing_fits() || weak_fit()) search_along_drifts();
  if (verdict_.residuals_wide) widen_band();
  if (verdict_.localized) probe_turns();
  if (verdict_.localized) meet_look_alikes();
  return answer();
}

// Correspondences in feature space, RANSAC's distinct hypotheses, ICP on each (coarse to
// fine) and the verification.
bool LocalizeCall::search() {
  const auto matches = match_features(map_.features(), map_.map->point_index().points(), q_,
                                      region_, cfg_, cfg_.matching);
  stage("matching");
  if (out_of_time()) return time_out("feature matching"), false;
  const auto hypotheses = search_poses(q_, map_.map->point_index(), matches, ransac_config(), cfg_);
  stage("ransac");
  if (out_of_time()) return time_out("RANSAC"), false;
  const RefineHooks hooks{[this](const char* name) { stage(name); },
                          [this] { return out_of_time(); }};
  Refinement first = refine(q_, hypotheses, surface_, cfg_, hooks);
  if (first.timed_out) return time_out("coarse ICP"), false;
  refined_ = std::move(first.candidates);
  // A levelled scan's true pose stays level through 6-DoF ICP; a hypothesis that tilts is a
  // wrong one and is dropped. Only when every candidate tilts was the claim itself false.
  if (options_.gravity_aligned && !refined_.empty()) {
    const double best_tilt = tilt_deg(refined_.front().icp.T_target_source);
    drop_tilted(refined_);
    if (refined_.empty())
      throw UnusableInput(
          "gravity_aligned was claimed, but every fit tilts the scan (the best by " +
          std::to_string(best_tilt) +
          " deg): the scan's z axis is not up; send it without gravity_aligned");
  }
  return true;
}

// Nothing found fits: the approximate FPFH search may have missed the scan's place (which
// neighbours a query meets depends on the package's randomized kd-trees), or RANSAC its few
// true matches. Match again, visiting more leaves, and sample more.
void LocalizeCall::rematch() {
  if (cfg_.rematch_checks_factor <= 1 || cfg_.matching.checks <= 0 || out_of_time()) return;
  registration::MatchConfig harder = cfg_.matching;
  harder.checks *= cfg_.rematch_checks_factor;
  const registration::RansacConfig rc = ransac_config();
  registration::RansacConfig longer = rc;
  longer.min_iterations = static_cast<int>(std::min<long long>(
      std::numeric_limits<int>::max(),
      static_cast<long long>(rc.min_iterations) * std::max(1, cfg_.rematch_iterations_factor)));
  longer.max_iterations = std::max(rc.max_iterations, longer.min_iterations);
  const auto matches =
      match_features(map_.features(), map_.map->point_index().points(), q_, region_, cfg_, harder);
  stage("rematch_match");
  const auto again = search_poses(q_, map_.map->point_index(), matches, longer, cfg_);
  stage("rematch");
  consider(again, false);
  stage("rematch_refine");
}

// Nothing found fits, or only weakly: the descriptors may have missed a plain drift, or
// found a look-alike of it. Candidates placed along the map's drifts get the same refinement
// and verdict.
void LocalizeCall::search_along_drifts() {
  if (!cfg_.drift_search.enabled || map_.drift_places.empty() || out_of_time()) return;
  std::optional<Eigen::Isometry3d> rival_of;  // a weak fit: only look-alikes of it
  if (!nothing_fits()) rival_of = refined_.front().icp.T_target_source;
  const auto along = map_.drift_candidates(q_, region_, options_.gravity_aligned, rival_of);
  stage("drift_search");
  consider(along, true);
  stage("drift_refine");
}

// The clouds predict a true fit's residual scale; a map that bends or a mine that changed
// spreads it wider, and such a fit is refused on the residual test even after the rematch and
// the drift search. The band then widens to what the best candidate's residuals show (up to
// the cap), every candidate is scored again in it, and the verdict is taken again.
void LocalizeCall::widen_band() {
  if (!cfg_.widen_band || refined_.empty()) return;
  const double seen = cfg_.band_sigmas * refined_.front().h.residual_sigma_m;
  r_.quality.measured.band_seen_m = seen;
  const double base = map_.config.verification.distance;
  const double widened = std::min(seen, max_band(cfg_, base));
  if (!std::isfinite(widened) || widened <= cfg_.verification.distance || base <= 0) return;
  set_band(cfg_, base, map_.config.icp_fine_kernel_scale, widened);
  r_.quality.measured.band_m = cfg_.verification.distance;
  rescore(refined_, q_, surface_, cfg_);
  merge(refined_, {}, q_, surface_, cfg_);
  verdict_ = judge();
}

// Before a fit is called unique: where else does the map look like the place it found? Each
// copy of that place is a precise competitor.
void LocalizeCall::meet_look_alikes() {
  if (!cfg_.look_alikes.enabled || q_.radius <= 0 || out_of_time()) return;
  const Eigen::Isometry3d T = refined_.front().icp.T_target_source;
  std::vector<registration::RansacCandidate> copies;
  const double radius = std::min(q_.radius, cfg_.look_alikes.radius);
  for (const auto& c : look_alikes(map_.descriptors(), T * q_.middle(), radius, cfg_.matching,
                                   cfg_.ransac, cfg_.look_alikes)) {
    copies.emplace_back();
    copies.back().T_target_source = c.T_map_map * T;
  }
  stage("look_alikes");
  if (copies.empty()) return;
  consider(copies, false);
  stage("look_alike_refine");
}

// Before a fit is called unique: poses turned off it compete (turn_probe.hpp).
void LocalizeCall::probe_turns() {
  if (out_of_time()) return;
  const auto starts =
      turn_starts(refined_.front().icp.T_target_source, q_.centroid, q_.radius, cfg_.turn_probe_m);
  if (starts.empty()) return;
  probe_near(refined_, starts, q_, surface_, cfg_);
  drop_tilted(refined_);
  verdict_ = judge();
  stage("turn_probe");
}

LocalizationResult LocalizeCall::answer() {
  r_.localized = verdict_.localized;
  r_.reason = verdict_.reason;
  r_.detail = verdict_.detail;
  r_.ambiguity_ratio = verdict_.ambiguity_ratio;
  // Poses are of the scan's own frame: undo the offset frame (p_offset = p_scan - origin).
  Eigen::Isometry3d T_offset_scan = Eigen::Isometry3d::Identity();
  T_offset_scan.translation() = -scan_.origin;
  const int keep = std::min<int>(options_.max_hypotheses, static_cast<int>(refined_.size()));
  for (int i = 0; i < keep; ++i) {
    Hypothesis h = refined_[static_cast<std::size_t>(i)].h;
    h.T_map_scan = h.T_map_scan * T_offset_scan;
    r_.hypotheses.push_back(h);
  }
  const map::MapPackage& map = *map_.map;
  if (!refined_.empty()) {
    const auto& best = refined_.front();
    r_.T_map_scan = best.icp.T_target_source * T_offset_scan;
    r_.pose_grid = to_grid_pose(r_.T_map_scan, map.origin(), map.crs());
    r_.quality.inlier_rmse_m = best.h.inlier_rmse_m;
    r_.quality.fitness = best.h.fitness;
    r_.quality.inliers = best.h.inliers;
    r_.quality.covariance = verdict_.covariance;
    r_.quality.degenerate_directions = verdict_.degenerate_directions;
    for (const auto& p : trajectory_.poses) {
      TimedPose tp;
      tp.t = p.t;
      tp.T_map_sensor = r_.T_map_scan * p.T;
      tp.grid = to_grid_pose(tp.T_map_sensor, map.origin(), map.crs());
      r_.trajectory.push_back(tp);
    }
    if (!r_.trajectory.empty()) r_.latest = r_.trajectory.back();
  }
  stage("verdict");
  r_.total_ms = ms_between(start_, Clock::now());
  return std::move(r_);
}

Verdict LocalizeCall::judge() const {
  VerdictInput vin;
  vin.drift_search = !refined_.empty() && refined_.front().from_drift_search;
  for (const auto& x : refined_) vin.hypotheses.push_back(x.h);
  if (!refined_.empty()) {
    vin.information = refined_.front().icp.information;
    vin.sigma = std::max(refined_.front().icp.inlier_rmse, 0.01);
  }
  vin.points_per_cell = q_.points_per_cell;
  vin.verification_distance = cfg_.verification.distance;
  vin.tolerance_m = options_.tolerance_m;
  vin.tolerance_deg = options_.tolerance_deg;
  return decide(vin, cfg_.verdict);
}

// More hypotheses, refined like the first and judged with them.
void LocalizeCall::consider(const std::vector<registration::RansacCandidate>& more,
                            bool from_drift_search) {
  Found found;
  if (!refined_.empty() && refined_.front().h.score >= cfg_.verdict.min_score)
    found.passing_best = refined_.front().h.score;
  for (const auto& x : refined_) found.poses.push_back(x.icp.T_target_source);
  Refinement extra = refine(q_, more, surface_, cfg_,
                            {[](const char*) {}, [this] { return out_of_time(); }}, found);
  drop_tilted(extra.candidates);
  for (auto& x : extra.candidates) x.from_drift_search = from_drift_search;
  merge(refined_, std::move(extra.candidates), q_, surface_, cfg_);
  verdict_ = judge();
}

void LocalizeCall::drop_tilted(std::vector<Refined>& candidates) const {
  if (!options_.gravity_aligned) return;
  std::erase_if(candidates, [&](const Refined& x) {
    return tilt_deg(x.icp.T_target_source) > cfg_.max_gravity_tilt_deg;
  });
}

registration::RansacConfig LocalizeCall::ransac_config() const {
  registration::RansacConfig rc = cfg_.ransac;
  rc.model = options_.gravity_aligned ? registration::RansacModel::gravity_4dof
                                      : registration::RansacModel::rigid_6dof;
  rc.seed = options_.seed;
  if (options_.gravity_aligned) rc.min_iterations = cfg_.gravity_min_iterations;
  rc.num_hypotheses = std::max(rc.num_hypotheses, options_.max_hypotheses);
  return rc;
}

void LocalizeCall::stage(const char* name) {
  const auto now = Clock::now();
  r_.timing.push_back({name, ms_between(lap_, now)});
  lap_ = now;
}

bool LocalizeCall::out_of_time() const {
  return ms_between(start_, Clock::now()) > options_.timeout_ms;
}

void LocalizeCall::time_out(const char* after) {
  r_.localized = false;
  r_.reason = Reason::timeout;
  r_.detail = std::string("timed out after ") + after;
  r_.total_ms = ms_between(start_, Clock::now());
}

}  // namespace adit::localize::detail
