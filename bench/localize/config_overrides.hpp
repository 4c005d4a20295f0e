#pragma once
// `adit-bench-localize --set NAME=VALUE`: the Localizer settings a calibration run varies,
// by the names of their LocalizerConfig fields, so two configurations can be compared on the
// same sections (thresholds are calibrated on simulator seeds, then scored on others).

#include <cstdlib>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "adit/localize/localizer_config.hpp"

namespace adit::bench {

using Setter = std::function<void(localize::LocalizerConfig&, double)>;

template <typename T>
Setter set(T localize::LocalizerConfig::*field) {
  return [field](localize::LocalizerConfig& c, double v) { c.*field = static_cast<T>(v); };
}

inline registration::RobustKernel kernel_of(const std::string& name, double v) {
  if (v != 0 && v != 1 && v != 2 && v != 3 && v != 4)
    throw std::invalid_argument("--set " + name +
                                ": expected 0 (none), 1 (huber), 2 (cauchy), 3 (tukey) or 4 "
                                "(geman_mcclure)");
  return static_cast<registration::RobustKernel>(v);
}

inline const std::map<std::string, Setter>& config_setters() {
  using C = localize::LocalizerConfig;
  static const std::map<std::string, Setter> setters = {
      {"max_matched_features", set(&C::max_matched_features)},
      {"icp_coarse_iterations", set(&C::icp_coarse_iterations)},
      {"icp_coarse_max_points", set(&C::icp_coarse_max_points)},
      {"icp_coarse_distance", set(&C::icp_coarse_distance)},
      {"icp_coarse_kernel",
       [](C& c, double v) { c.icp_coarse_kernel = kernel_of("icp_coarse_kernel", v); }},
      {"icp_coarse_kernel_cells", set(&C::icp_coarse_kernel_cells)},
      {"icp_max_points", set(&C::icp_max_points)},
      {"gravity_icp_max_points", set(&C::gravity_icp_max_points)},
      {"gravity_min_iterations", set(&C::gravity_min_iterations)},
      {"gravity_tilt_sigma_deg", set(&C::gravity_tilt_sigma_deg)},
      {"rematch_checks_factor", set(&C::rematch_checks_factor)},
      {"rematch_iterations_factor", set(&C::rematch_iterations_factor)},
      {"max_fine_hypotheses", set(&C::max_fine_hypotheses)},
      {"fine_score_ratio", set(&C::fine_score_ratio)},
      {"search_elsewhere", set(&C::search_elsewhere)},
      {"free_space.voxel", [](C& c, double v) { c.verification.free_space.voxel = v; }},
      {"free_space_weight", [](C& c, double v) { c.verification.free_space_weight = v; }},
      {"slide_probe",  // 0: off; d > 0: probe at d and 3d metres
       [](C& c, double v) {
         c.slide_probe_m.clear();
         if (v > 0) c.slide_probe_m = {v, 3 * v};
       }},
      {"turn_probe",  // 0: off; d > 0: probe at d and 2d metres at the scan's radius
       [](C& c, double v) {
         c.turn_probe_m.clear();
         if (v > 0) c.turn_probe_m = {v, 2 * v};
       }},
      {"elsewhere_share", set(&C::elsewhere_share)},
      {"matching.k", [](C& c, double v) { c.matching.k = static_cast<int>(v); }},
      {"matching.checks", [](C& c, double v) { c.matching.checks = static_cast<int>(v); }},
      {"icp_fine_kernel",
       [](C& c, double v) { c.icp_fine_kernel = kernel_of("icp_fine_kernel", v); }},
      {"icp_fine_kernel_scale", set(&C::icp_fine_kernel_scale)},
      {"icp.max_iterations", [](C& c, double v) { c.icp.max_iterations = static_cast<int>(v); }},
      {"ransac.max_iterations",
       [](C& c, double v) { c.ransac.max_iterations = static_cast<int>(v); }},
      {"ransac.max_validations",
       [](C& c, double v) { c.ransac.max_validations = static_cast<int>(v); }},
      {"ransac.preemptive_points",
       [](C& c, double v) { c.ransac.preemptive_points = static_cast<int>(v); }},
      {"ransac.min_iterations",
       [](C& c, double v) { c.ransac.min_iterations = static_cast<int>(v); }},
      {"ransac.num_hypotheses",
       [](C& c, double v) { c.ransac.num_hypotheses = static_cast<int>(v); }},
      {"ransac.max_validation_points",
       [](C& c, double v) { c.ransac.max_validation_points = static_cast<int>(v); }},
      {"ransac.vertical_tolerance", [](C& c, double v) { c.ransac.vertical_tolerance = v; }},
      {"ransac.candidate_ratio", [](C& c, double v) { c.ransac.candidate_ratio = v; }},
      {"ransac.inlier_distance", [](C& c, double v) { c.ransac.inlier_distance = v; }},
      {"drift_search", [](C& c, double v) { c.drift_search.enabled = v != 0; }},
      {"drift_search.roll_steps",
       [](C& c, double v) { c.drift_search.roll_steps = static_cast<int>(v); }},
      {"drift_search.max_hypotheses",
       [](C& c, double v) { c.drift_search.max_hypotheses = static_cast<int>(v); }},
      {"drift_search.place_spacing", [](C& c, double v) { c.drift_search.place_spacing = v; }},
      {"drift_search.hit_voxel", [](C& c, double v) { c.drift_search.hit_voxel = v; }},
      {"drift_search.hit_normal_deg", [](C& c, double v) { c.drift_search.hit_normal_deg = v; }},
      {"drift_recheck_below", [](C& c, double v) { c.drift_recheck_below = v; }},
      {"look_alikes.enabled", [](C& c, double v) { c.look_alikes.enabled = v != 0; }},
      {"look_alikes.min_fitness", [](C& c, double v) { c.look_alikes.min_fitness = v; }},
      {"look_alikes.margin", [](C& c, double v) { c.look_alikes.margin = v; }},
      {"look_alikes.radius", [](C& c, double v) { c.look_alikes.radius = v; }},
      {"look_alikes.neighbors",
       [](C& c, double v) { c.look_alikes.neighbors = static_cast<int>(v); }},
      {"look_alikes.max_features",
       [](C& c, double v) { c.look_alikes.max_features = static_cast<int>(v); }},
      {"look_alikes.min_iterations",
       [](C& c, double v) { c.look_alikes.min_iterations = static_cast<int>(v); }},
      {"drift_search.settle_candidates",
       [](C& c, double v) { c.drift_search.settle_candidates = static_cast<int>(v); }},
      {"drift_search.score_points",
       [](C& c, double v) { c.drift_search.score_points = static_cast<int>(v); }},
      {"drift_search.rank_points",
       [](C& c, double v) { c.drift_search.rank_points = static_cast<int>(v); }},
      {"drift_search.rival_share", [](C& c, double v) { c.drift_search.rival_share = v; }},
      {"drift_search.settle_voxel", [](C& c, double v) { c.drift_search.settle_voxel = v; }},
      {"drift_search.settle_step", [](C& c, double v) { c.drift_search.settle_step = v; }},
      {"drift_search.settle_roll_deg", [](C& c, double v) { c.drift_search.settle_roll_deg = v; }},
      {"drift_search.refine_distance", [](C& c, double v) { c.drift_search.refine_distance = v; }},
      {"band_sigmas", set(&C::band_sigmas)},  // 0: the fixed verification.distance
      {"max_band_cells", set(&C::max_band_cells)},
      {"widen_band", set(&C::widen_band)},
      {"icp_min_step_band_share", set(&C::icp_min_step_band_share)},
      {"fine_only_deciders", set(&C::fine_only_deciders)},
      {"verification.distance", [](C& c, double v) { c.verification.distance = v; }},
      {"verification.num_threads",
       [](C& c, double v) { c.verification.num_threads = static_cast<int>(v); }},
      {"verdict.min_score", [](C& c, double v) { c.verdict.min_score = v; }},
      {"verdict.max_rmse_ratio", [](C& c, double v) { c.verdict.max_rmse_ratio = v; }},
      {"verdict.ambiguity_ratio", [](C& c, double v) { c.verdict.ambiguity_ratio = v; }},
      {"verdict.rival_max_rmse_ratio", [](C& c, double v) { c.verdict.rival_max_rmse_ratio = v; }},
      {"verdict.ambiguity_ratio_drift",
       [](C& c, double v) { c.verdict.ambiguity_ratio_drift = v; }},
  };
  return setters;
}

/// Applies "NAME=VALUE"; throws std::invalid_argument naming the known settings otherwise.
inline void apply_override(localize::LocalizerConfig& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string name = assignment.substr(0, eq);
  const auto it = config_setters().find(name);
  char* end = nullptr;
  const std::string value = eq == std::string::npos ? "" : assignment.substr(eq + 1);
  const double v = std::strtod(value.c_str(), &end);
  if (it == config_setters().end() || value.empty() || *end != '\0') {
    std::string known;
    for (const auto& [k, _] : config_setters()) known += " " + k;
    throw std::invalid_argument("--set " + assignment + ": expected NAME=NUMBER, NAME one of" +
                                known);
  }
  it->second(config, v);
}

}  // namespace adit::bench
