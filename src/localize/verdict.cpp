#include "adit/localize/verdict.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace adit::localize {
namespace {

std::string format(const char* fmt, double a, double b = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

std::string direction_name(const Eigen::Vector3d& d, const char* kind) {
  char buf[96];
  const Eigen::Vector3d u = d.x() < 0 || (d.x() == 0 && d.y() < 0) ? Eigen::Vector3d(-d) : d;
  std::snprintf(buf, sizeof buf, "%s along (%.2f, %.2f, %.2f)", kind, u.x(), u.y(), u.z());
  return buf;
}

// The best score's nearest rival among the distinct poses whose residuals pass the test the
// best must pass: second / best.
double rival_ratio(const VerdictInput& in, const VerdictConfig& config) {
  const double best = in.hypotheses[0].score;
  double second = 0.0;
  const double rival_rmse = config.rival_max_rmse_ratio * in.verification_distance;
  for (std::size_t i = 1; i < in.hypotheses.size(); ++i) {
    const Hypothesis& h = in.hypotheses[i];
    if (config.rival_max_rmse_ratio > 0 && h.inlier_rmse_m > rival_rmse) continue;
    second = std::max(second, h.score);
  }
  return best > 0 ? second / best : 0.0;
}

// How well the best pose is held: its largest position and orientation sigmas against the
// caller's tolerance.
struct Spread {
  double sigma_t = 0, sigma_r_deg = 0;
  bool weak_t = false, weak_r = false;
};

// The covariance (inflated for correlated neighbours) and the directions it leaves loose.
Spread spread_of(const VerdictInput& in, Verdict& v) {
  Spread s;
  const double inflation = std::max(1.0, in.points_per_cell);
  v.covariance = in.information.covariance(in.sigma) * inflation;
  Eigen::Vector3d t_dir, r_dir;
  s.sigma_t = largest_sigma(v.covariance.topLeftCorner<3, 3>(), &t_dir);
  s.sigma_r_deg = largest_sigma(v.covariance.bottomRightCorner<3, 3>(), &r_dir) * 180.0 / M_PI;
  for (const int i : in.information.weak_directions)
    v.degenerate_directions.emplace_back(pose_axis_name(in.information.dominant_axis(i)));
  s.weak_t = s.sigma_t > in.tolerance_m;
  s.weak_r = s.sigma_r_deg > in.tolerance_deg;
  if (s.weak_t) v.degenerate_directions.push_back(direction_name(t_dir, "translation"));
  if (s.weak_r) v.degenerate_directions.push_back(direction_name(r_dir, "rotation"));
  return s;
}

}  // namespace

double largest_sigma(const Eigen::Matrix3d& block, Eigen::Vector3d* direction) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(block);
  if (direction) *direction = es.eigenvectors().col(2);
  return std::sqrt(std::max(0.0, es.eigenvalues()(2)));
}

// The first test the best fails refuses it: support, residuals, rivals (stricter for a fit
// weak along the drift and for the drift search's), then its spread.
Verdict decide(const VerdictInput& in, const VerdictConfig& config) {
  Verdict v;
  if (in.hypotheses.empty()) {
    v.reason = Reason::no_overlap;
    v.detail = "no pose hypothesis survived registration: the scan matches nothing in the map";
    return v;
  }
  const double best = in.hypotheses[0].score;
  v.ambiguity_ratio = rival_ratio(in, config);
  const auto [sigma_t, sigma_r_deg, weak_t, weak_r] = spread_of(in, v);

  if (best < config.min_score) {
    v.reason = Reason::no_overlap;
    v.detail = format(
        "best hypothesis supports only %.0f%% of the scan (needs %.0f%%): the scan does not "
        "overlap the map, or not enough to tell",
        100 * best, 100 * config.min_score);
  } else if (in.hypotheses[0].inlier_rmse_m > config.max_rmse_ratio * in.verification_distance) {
    v.reason = Reason::no_overlap;
    v.residuals_wide = true;
    v.detail = format(
        "the best fit's residuals spread over the whole inlier band (RMSE %.3f m, a match "
        "stays under %.3f m): the map has a drift that resembles the scan, not the scan's",
        in.hypotheses[0].inlier_rmse_m, config.max_rmse_ratio * in.verification_distance);
  } else if (v.ambiguity_ratio >= config.ambiguity_ratio) {
    v.reason = Reason::ambiguous;
    v.detail = format(
        "two distinct poses fit almost equally well (second/best score %.2f, threshold %.2f): "
        "the drift looks alike there; send a longer scan or a prior",
        v.ambiguity_ratio, config.ambiguity_ratio);
  } else if (!in.information.weak_directions.empty() &&
             v.ambiguity_ratio >= config.ambiguity_ratio_weak) {
    v.reason = Reason::ambiguous;
    v.detail = format(
        "the best fit is weak along the drift and a distinct pose scores %.2f of it (threshold "
        "%.2f for weak fits): it may have slid; send a longer scan or a prior",
        v.ambiguity_ratio, config.ambiguity_ratio_weak);
  } else if (in.drift_search && v.ambiguity_ratio >= config.ambiguity_ratio_drift) {
    v.reason = Reason::ambiguous;
    v.detail = format(
        "only a search along the map's drifts found a fit, and a distinct pose scores %.2f of "
        "it (threshold %.2f for such fits): the scan has little of its own; send a longer "
        "scan or a prior",
        v.ambiguity_ratio, config.ambiguity_ratio_drift);
  } else if (weak_t || weak_r) {
    v.reason = Reason::degenerate;
    v.detail = weak_t ? format(
                            "the position is unconstrained along one direction (1 sigma "
                            "%.2f m > tolerance %.2f m): a featureless stretch",
                            sigma_t, in.tolerance_m)
                      : format(
                            "the orientation is poorly constrained (1 sigma %.2f deg > "
                            "tolerance %.2f deg)",
                            sigma_r_deg, in.tolerance_deg);
  } else {
    v.localized = true;
    v.detail = format(
        "localized: %.0f%% of the scan supported, the next distinct pose that fits as tightly "
        "scores %.2f of the best",
        100 * best, v.ambiguity_ratio);
  }
  return v;
}

}  // namespace adit::localize
