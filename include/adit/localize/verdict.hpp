#pragma once
// The verdict: `localized` only when the best hypothesis is well supported, clearly better
// than the next distinct one, and constrained in every direction to the caller's tolerance.
// Otherwise `no_overlap`, `ambiguous` or `degenerate`, with the evidence.

#include <string>
#include <vector>

#include "adit/localize/result.hpp"
#include "adit/registration/information.hpp"

namespace adit::localize {

struct VerdictConfig {
  /// Best score below this: nothing in the map fits (a scan from elsewhere).
  double min_score = 0.35;
  /// The best's inlier RMSE / the verification distance above this: its residuals spread
  /// over the whole inlier band (uniform residuals give 1/sqrt(3) = 0.58), as when a drift
  /// that merely resembles the scan's is fitted; a true fit sits at the sensor's noise.
  /// Measured in a 0.10 m band: true fits 0.28-0.34 (0.40 on a real outdoor pair, 0.47 with
  /// twice the simulated noise); wrong answers that passed min_score 0.50-0.52, slides along
  /// a drift 0.46-0.48. Refused as no_overlap.
  double max_rmse_ratio = 0.42;
  /// Second-best distinct score / best score at or above this: ambiguous.
  double ambiguity_ratio = 0.85;
  /// A distinct pose competes with the best only when its own residuals pass the test the
  /// best must pass (inlier RMSE / verification distance at most this, as max_rmse_ratio;
  /// 0: every pose competes). A looser fit is a place that resembles the scan's, not one the
  /// scan could be at: as the best it would be refused. In the held-out run at 2a55ef0 the
  /// gravity-aligned iPad sections refused with the truth first lost to poses 0.7-60 m away
  /// at RMSE 0.046-0.055 m (the truth's 0.028-0.036 m), while twin-drift copies fit as tightly
  /// as the truth (0.032-0.035 m) and still compete. Calibration, seeds 1-3, Localizer seed 1:
  /// five feature presets, 135 in-map sections and 30 negatives per search, iPad correct
  /// 39 -> 44 of 45 gravity-aligned and 27 -> 29 6-DoF, VLP-16 and ZEB-REVO 90 of 90 either
  /// way, localized outside 0.1 m / 0.5 deg unchanged (1 and 8); twin and straight drifts, 36
  /// in-map sections and 12 negatives per variant (gravity-aligned, 6-DoF, gravity-aligned
  /// with 5% stray points): nothing localized before or after.
  double rival_max_rmse_ratio = 0.42;
  /// The same when the best fit has a weak direction (registration::Information): a fit
  /// that barely holds along the drift and has a competitor is a slide, not a match. Every
  /// localized answer with a weak direction in two benchmark runs was wrong (ratios 0.69 and
  /// 0.79); a weak fit without a competitor is still localized.
  double ambiguity_ratio_weak = 0.5;
  /// The same when the best candidate is the drift search's (the descriptors found nothing
  /// that fits, so the scan has little that is its own). On twin drifts with 5% stray points
  /// the drift search's best was the twin 40 m off in 9 of 16 answers, at ratios 0.69-0.82;
  /// its right answers were at 0.49-0.83. At 0.6 no answer is wrong that was not before, and
  /// 5 more of 612 in-map sections are right than without the search (twin seeds 1-3,
  /// straight 2, intersection 1, curved 2, Localizer seeds 1-2, 6-DoF and gravity-aligned,
  /// with and without 5% stray points: 432; five feature presets, seeds 2-3, both searches:
  /// 180).
  double ambiguity_ratio_drift = 0.6;
  /// Points closer than this (m) are not independent evidence: the covariance is
  /// inflated by (points per cell of this size), since neighbouring residuals correlate.
  /// Calibrated on the seed-1 gravity runs of six presets (41 sections whose best pose is
  /// the truth): at 1.0 m the true error was 0.02-0.88 of the largest translation 1-sigma
  /// (median 0.24) and 0.02-0.76 of the rotation one (median 0.14), so the reported
  /// covariance overstated the error about fourfold and refused four correct iPad fits as
  /// degenerate (1-sigma 1.1-1.2 deg, true errors 0.02-0.50 deg). 0.5 m (about the fine
  /// normals' radius, over which residuals do correlate) halves sigma: the median error is
  /// then 0.5 (translation) and 0.3 (rotation) of 1-sigma, the worst 1.8 and 1.5.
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
