#pragma once
// The verdict: `localized` only when the best hypothesis is well supported, clearly better
// than the next distinct one, and constrained in every direction to the caller's tolerance.
// Otherwise `no_overlap`, `ambiguous` or `degenerate`, with the evidence.

#include <string>
#include <vector>

#include "adit/localize/result.hpp"
#include "adit/registration/information.hpp"

namespace adit::localize {

/// The measurements behind these defaults: docs/calibration-history.md.
struct VerdictConfig {
  /// Best score below this: nothing in the map fits (a scan from elsewhere).
  double min_score = 0.35;
  /// The best's inlier RMSE / the verification distance above this: its residuals spread
  /// over the whole inlier band (uniform residuals give 1/sqrt(3) = 0.58), as when a drift
  /// that merely resembles the scan's is fitted; a true fit sits at the sensor's noise.
  /// Set between true fits (a real outdoor pair's too) and wrong fits or slides. Refused as
  /// no_overlap.
  double max_rmse_ratio = 0.42;
  /// Second-best distinct score / best score at or above this: ambiguous.
  double ambiguity_ratio = 0.85;
  /// A distinct pose competes with the best only when its own residuals pass the test the
  /// best must pass (inlier RMSE / verification distance at most this, as max_rmse_ratio;
  /// 0: every pose competes). A looser fit is a place that resembles the scan's, not one the
  /// scan could be at: as the best it would be refused.
  double rival_max_rmse_ratio = 0.42;
  /// The same when the best fit has a weak direction (registration::Information): a fit
  /// that barely holds along the drift and has a competitor is a slide, not a match; a weak
  /// fit without a competitor is still localized.
  double ambiguity_ratio_weak = 0.5;
  /// The same when the best candidate is the drift search's (the descriptors found nothing
  /// that fits, so the scan has little that is its own): stricter, since its best is often a
  /// twin with the truth close behind.
  double ambiguity_ratio_drift = 0.6;
  /// Points closer than this (m) are not independent evidence: the covariance is
  /// inflated by (points per cell of this size), since neighbouring residuals correlate.
  /// About the fine normals' radius, over which residuals do correlate; longer overstated
  /// the error and refused correct iPad fits as degenerate.
  double correlation_length = 0.5;
};

struct Verdict {
  bool localized = false;
  Reason reason = Reason::none;
  std::string detail;
  double ambiguity_ratio = 0;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<std::string> degenerate_directions;
  bool residuals_wide = false;  ///< refused because the best fit's residuals fill the band
};

struct VerdictInput {
  std::vector<Hypothesis> hypotheses;     ///< verified, best first, pairwise distinct
  registration::Information information;  ///< of the best hypothesis' final ICP
  double sigma = 0.05;                    ///< m, residual scale (the best's inlier RMSE)
  double verification_distance = 0.10;    ///< m, inlier band the hypotheses were scored in
  double points_per_cell = 1.0;           ///< scan points per correlation cell (>= 1)
  double tolerance_m = 0.3;               ///< 1σ accepted along a weak direction
  double tolerance_deg = 1.0;
  bool drift_search = false;  ///< the best hypothesis is the drift search's
};

Verdict decide(const VerdictInput& input, const VerdictConfig& config = {});

/// Largest 1σ of a 3×3 covariance block (the translation or rotation block of
/// Verdict::covariance) and, when `direction` is given, its unit direction.
double largest_sigma(const Eigen::Matrix3d& block, Eigen::Vector3d* direction = nullptr);

}  // namespace adit::localize
