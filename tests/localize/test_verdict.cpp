#include <gtest/gtest.h>

#include "adit/localize/verdict.hpp"

using namespace adit::localize;
using adit::registration::make_information;
using adit::registration::Matrix6d;

namespace {

Hypothesis hyp(double score) {
  Hypothesis h;
  h.score = score;
  return h;
}

VerdictInput input(std::vector<double> scores, const Matrix6d& H) {
  VerdictInput in;
  for (double s : scores) in.hypotheses.push_back(hyp(s));
  in.information =
      make_information(H, 5000, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 4.0);
  in.sigma = 0.03;
  in.points_per_cell = 10;
  return in;
}

Matrix6d well_constrained() {
  return Matrix6d::Identity() * 2000.0;
}

}  // namespace

TEST(Verdict, ClearWinnerIsLocalized) {
  const auto v = decide(input({0.8, 0.3}, well_constrained()));
  EXPECT_TRUE(v.localized);
  EXPECT_EQ(v.reason, Reason::none);
  EXPECT_NEAR(v.ambiguity_ratio, 0.375, 1e-12);
  EXPECT_TRUE(v.degenerate_directions.empty());
  // Covariance: sigma^2 H^-1 inflated by points per cell.
  EXPECT_NEAR(v.covariance(0, 0), 0.03 * 0.03 / 2000.0 * 10, 1e-12);
}

TEST(Verdict, CloseSecondIsAmbiguous) {
  const auto v = decide(input({0.8, 0.75}, well_constrained()));
  EXPECT_FALSE(v.localized);
  EXPECT_EQ(v.reason, Reason::ambiguous);
  EXPECT_NE(v.detail.find("0.94"), std::string::npos) << v.detail;
}

TEST(Verdict, AFitOnlyTheDriftSearchFoundNeedsAClearerMargin) {
  VerdictInput in = input({0.8, 0.56}, well_constrained());  // ratio 0.70
  EXPECT_TRUE(decide(in).localized);
  in.drift_search = true;
  const auto v = decide(in);
  EXPECT_FALSE(v.localized);
  EXPECT_EQ(v.reason, Reason::ambiguous);
  EXPECT_NE(v.detail.find("drifts"), std::string::npos) << v.detail;
  in.hypotheses[1].score = 0.4;  // ratio 0.50
  EXPECT_TRUE(decide(in).localized);
}

TEST(Verdict, PoorSupportIsNoOverlap) {
  const auto v = decide(input({0.1}, well_constrained()));
  EXPECT_FALSE(v.localized);
  EXPECT_EQ(v.reason, Reason::no_overlap);
  EXPECT_EQ(decide(VerdictInput{}).reason, Reason::no_overlap);
}

TEST(Verdict, ResidualsSpreadOverTheBandAreNoOverlap) {
  VerdictInput in = input({0.6, 0.2}, well_constrained());
  in.verification_distance = 0.10;
  in.hypotheses[0].inlier_rmse_m = 0.052;  // near 0.10 / sqrt(3): a look-alike surface
  const auto v = decide(in);
  EXPECT_FALSE(v.localized);
  EXPECT_EQ(v.reason, Reason::no_overlap);
  EXPECT_TRUE(v.residuals_wide);  // the Localizer may judge it again in a wider band
  EXPECT_NE(v.detail.find("0.052"), std::string::npos) << v.detail;
  in.hypotheses[0].inlier_rmse_m = 0.030;  // at the sensor's noise: a match
  EXPECT_TRUE(decide(in).localized);
  EXPECT_FALSE(decide(input({0.1}, well_constrained())).residuals_wide);  // poor support
  in.verification_distance = 0.20;  // the same residuals in a wider band are tight
  in.hypotheses[0].inlier_rmse_m = 0.052;
  EXPECT_TRUE(decide(in).localized);
}

TEST(Verdict, ALooseRivalDoesNotCompete) {
  // An iPad strip of wall (held-out curved_drift s8): the truth at RMSE 0.031 m, another
  // place 60 m away at 0.80 of its score and RMSE 0.053 m, in a 0.10 m band.
  VerdictInput in = input({0.606, 0.484, 0.3}, well_constrained());
  in.verification_distance = 0.10;
  in.hypotheses[0].inlier_rmse_m = 0.031;
  in.hypotheses[1].inlier_rmse_m = 0.053;
  in.hypotheses[2].inlier_rmse_m = 0.034;
  VerdictConfig counts_all;
  counts_all.ambiguity_ratio = 0.75;
  counts_all.rival_max_rmse_ratio = 0.0;
  EXPECT_EQ(decide(in, counts_all).reason, Reason::ambiguous);
  VerdictConfig tight = counts_all;
  tight.rival_max_rmse_ratio = 0.42;
  const auto v = decide(in, tight);
  EXPECT_TRUE(v.localized) << v.detail;
  EXPECT_NEAR(v.ambiguity_ratio, 0.3 / 0.606, 1e-12);  // the next tight fit is the rival
  // A rival as tight as the best still competes: a twin drift.
  in.hypotheses[1].inlier_rmse_m = 0.033;
  EXPECT_EQ(decide(in, tight).reason, Reason::ambiguous);
}

TEST(Verdict, UnconstrainedAxisBeyondToleranceIsDegenerate) {
  Matrix6d H = well_constrained();
  H(0, 0) = 1e-3;  // x barely constrained: sigma_x = 0.03 * sqrt(10 / 1e-3) = 3 m
  const auto v = decide(input({0.8}, H));
  EXPECT_FALSE(v.localized);
  EXPECT_EQ(v.reason, Reason::degenerate);
  ASSERT_FALSE(v.degenerate_directions.empty());
  EXPECT_EQ(v.degenerate_directions.front(), "x");
}

TEST(Verdict, WeakAxisWithinToleranceIsLocalizedAndSaysSo) {
  Matrix6d H = well_constrained();
  H(0, 0) = 20.0;  // weak against the others (1%), but sigma_x = 0.03 * sqrt(10/20) = 2 cm
  const auto v = decide(input({0.8}, H));
  EXPECT_TRUE(v.localized);
  ASSERT_FALSE(v.degenerate_directions.empty());
  EXPECT_EQ(v.degenerate_directions.front(), "x");
  // With a competitor at 0.7 of its score, a weak fit is not trusted (a well constrained
  // one is).
  const auto w = decide(input({0.8, 0.56}, H));
  EXPECT_FALSE(w.localized);
  EXPECT_EQ(w.reason, Reason::ambiguous);
  EXPECT_NE(w.detail.find("weak"), std::string::npos) << w.detail;
  EXPECT_TRUE(decide(input({0.8, 0.56}, well_constrained())).localized);
}
