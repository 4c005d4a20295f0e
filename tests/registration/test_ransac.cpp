// RANSAC on synthetic correspondences: a known share of true matches among random ones.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "adit/registration/ransac.hpp"
#include "tunnel_fixture.hpp"

namespace adit::registration {
namespace {

using test::pose_error;

struct Synthetic {
  Points source, target;
  Correspondences corr;
  Eigen::Isometry3d T_true;
};

// Source and target sampled independently from the curved drift (about 0.5 m spacing);
// a share `inlier_ratio` of the correspondences pair a source point with the target point
// nearest its true position, the rest pair it with a random target point.
Synthetic make_setup(double inlier_ratio, std::uint64_t seed, bool gravity = false) {
  static const test::SyntheticDrift drift(true);
  std::mt19937_64 rng(seed);
  Synthetic s;
  s.T_true =
      gravity ? test::random_transform(rng, 0.0, 50.0) : test::random_transform(rng, 20.0, 50.0);
  const auto tgt = drift.sample(drift.sensor(30.0), 20.0, 4.0, 0.02, seed * 3 + 1);
  const auto src = drift.sample(drift.sensor(38.0), 20.0, 4.0, 0.02, seed * 3 + 2);
  s.target = tgt.points;
  s.source = test::transform(src, s.T_true.inverse()).points;
  const PointIndex index(s.target);
  std::uniform_real_distribution<double> U(0, 1);
  std::uniform_int_distribution<int> any(0, static_cast<int>(s.target.size()) - 1);
  for (std::size_t i = 0; i < s.source.size(); ++i) {
    const Eigen::Vector3f world = (s.T_true * s.source[i].cast<double>()).cast<float>();
    const Neighbor nb = index.nearest(world, 0.5f);
    if (nb.found() && U(rng) < inlier_ratio)
      s.corr.push_back({static_cast<int>(i), nb.index, 0.f});
    else
      s.corr.push_back({static_cast<int>(i), any(rng), 1.f});
  }
  return s;
}

TEST(Ransac, RecoversPoseFromTenPercentInliers) {
  const Synthetic s = make_setup(0.10, 1);
  const PointIndex target(s.target);
  const RansacResult r = ransac(s.source, target, s.corr);
  ASSERT_FALSE(r.hypotheses.empty());
  const auto [dt, dr] = pose_error(r.hypotheses.front().T_target_source, s.T_true);
  std::printf(
      "best: %.3f m %.3f deg, fitness %.3f, corr inliers %d; iterations %lld (needed "
      "%lld), rejected degenerate %lld edge %lld inliers %lld, duplicates %lld, "
      "validations %lld\n",
      dt, dr, r.hypotheses.front().fitness, r.hypotheses.front().correspondence_inliers,
      r.stats.iterations, r.stats.required_iterations, r.stats.rejected_degenerate,
      r.stats.rejected_edge_length, r.stats.rejected_inliers, r.stats.duplicates,
      r.stats.validations);
  EXPECT_LT(dt, 0.5);
  EXPECT_LT(dr, 3.0);
  EXPECT_GT(r.hypotheses.front().fitness, 0.5);
  // The edge-length check rejects most random samples before any fit.
  EXPECT_GT(r.stats.rejected_edge_length, r.stats.iterations / 2);
  EXPECT_LE(r.stats.rejected_degenerate + r.stats.rejected_edge_length, r.stats.iterations);
  EXPECT_GE(r.stats.iterations, r.stats.required_iterations);
  EXPECT_LE(r.stats.validations, RansacConfig{}.max_validations);
  // A floor on the sample count overrides the early stop.
  RansacConfig floor;
  floor.min_iterations = 30000;
  const RansacResult f = ransac(s.source, target, s.corr, floor);
  EXPECT_GE(f.stats.iterations, 30000);
  EXPECT_GE(f.stats.required_iterations, 30000);
}

TEST(Ransac, ReturnsDistinctHypothesesBestFirst) {
  const Synthetic s = make_setup(0.10, 2);
  const PointIndex target(s.target);
  RansacConfig cfg;
  cfg.num_hypotheses = 4;
  cfg.min_inliers = 3;  // validate weak hypotheses too, so that runner-ups exist
  cfg.candidate_ratio = 0.0;
  const RansacResult r = ransac(s.source, target, s.corr, cfg);
  ASSERT_GE(r.hypotheses.size(), 2u);
  EXPECT_LE(r.hypotheses.size(), 4u);
  for (std::size_t i = 0; i < r.hypotheses.size(); ++i) {
    for (std::size_t j = i + 1; j < r.hypotheses.size(); ++j) {
      EXPECT_TRUE(distinct(r.hypotheses[i].T_target_source, r.hypotheses[j].T_target_source, cfg));
      EXPECT_GE(r.hypotheses[i].fitness, r.hypotheses[j].fitness);
    }
  }
  const auto [dt, dr] = pose_error(r.hypotheses.front().T_target_source, s.T_true);
  EXPECT_LT(dt, 0.5);
  EXPECT_LT(dr, 3.0);
  // The runner-ups are other poses: each one is far from the truth.
  for (std::size_t i = 1; i < r.hypotheses.size(); ++i) {
    const auto [ti, ri] = pose_error(r.hypotheses[i].T_target_source, s.T_true);
    EXPECT_TRUE(ti > cfg.distinct_translation || ri > cfg.distinct_rotation_deg);
  }
}

TEST(Ransac, DeterministicAndIndependentOfThreads) {
  const Synthetic s = make_setup(0.08, 3);
  const PointIndex target(s.target);
  RansacConfig one, two;
  two.num_threads = 2;
  const RansacResult a = ransac(s.source, target, s.corr, one);
  const RansacResult b = ransac(s.source, target, s.corr, two);
  const RansacResult c = ransac(s.source, target, s.corr, one);
  ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size());
  ASSERT_EQ(a.hypotheses.size(), c.hypotheses.size());
  for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
    EXPECT_TRUE(a.hypotheses[i].T_target_source.matrix() ==
                b.hypotheses[i].T_target_source.matrix());
    EXPECT_TRUE(a.hypotheses[i].T_target_source.matrix() ==
                c.hypotheses[i].T_target_source.matrix());
    EXPECT_EQ(a.hypotheses[i].fitness, b.hypotheses[i].fitness);
  }
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.validations, b.stats.validations);
  EXPECT_EQ(a.stats.rejected_edge_length, b.stats.rejected_edge_length);
  RansacConfig other = one;
  other.seed = 12345;
  const RansacResult d = ransac(s.source, target, s.corr, other);
  EXPECT_NE(a.stats.rejected_edge_length, d.stats.rejected_edge_length);  // another stream
}

TEST(Ransac, GravityFourDofNeedsFewerIterations) {
  const Synthetic s = make_setup(0.06, 4, true);
  const PointIndex target(s.target);
  RansacConfig four;
  four.model = RansacModel::gravity_4dof;
  const RansacResult r4 = ransac(s.source, target, s.corr, four);
  const RansacResult r6 = ransac(s.source, target, s.corr);
  ASSERT_FALSE(r4.hypotheses.empty());
  const Eigen::Isometry3d& T = r4.hypotheses.front().T_target_source;
  const auto [dt, dr] = pose_error(T, s.T_true);
  std::printf("4-DoF: %.3f m %.3f deg after %lld iterations; 6-DoF needed %lld\n", dt, dr,
              r4.stats.iterations, r6.stats.required_iterations);
  EXPECT_LT(dt, 0.5);
  EXPECT_LT(dr, 3.0);
  // Only yaw: the z axis is kept exactly.
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-12);
  EXPECT_LT(r4.stats.required_iterations, r6.stats.required_iterations);
}

TEST(Ransac, GravityHeightCheckRejectsSamplesBeforeTheFit) {
  const Synthetic s = make_setup(0.06, 4, true);
  const PointIndex target(s.target);
  RansacConfig plain;
  plain.model = RansacModel::gravity_4dof;
  plain.min_iterations = 20000;
  RansacConfig height = plain;
  height.vertical_tolerance = 0.5;
  const RansacResult a = ransac(s.source, target, s.corr, plain);
  const RansacResult b = ransac(s.source, target, s.corr, height);
  ASSERT_FALSE(b.hypotheses.empty());
  const auto [dt, dr] = pose_error(b.hypotheses.front().T_target_source, s.T_true);
  std::printf(
      "height check: %lld of %lld samples rejected before a fit (without: %lld); "
      "%.3f m %.3f deg\n",
      b.stats.rejected_edge_length, b.stats.iterations, a.stats.rejected_edge_length, dt, dr);
  EXPECT_LT(dt, 0.5);
  EXPECT_LT(dr, 3.0);
  // Of the random pairs that pass the edge-length check, most differ in height change by
  // more than 0.5 m: the check spares their fit and inlier count.
  const long long passed = a.stats.iterations - a.stats.rejected_edge_length;
  EXPECT_GT(b.stats.rejected_edge_length - a.stats.rejected_edge_length, passed / 2);
}

TEST(Ransac, ValidationOnAnEvenSubsetKeepsThePose) {
  const Synthetic s = make_setup(0.10, 1);
  const PointIndex target(s.target);
  RansacConfig thin;
  thin.max_validation_points = static_cast<int>(s.source.size() / 4);
  const RansacResult all = ransac(s.source, target, s.corr);
  const RansacResult sub = ransac(s.source, target, s.corr, thin);
  ASSERT_FALSE(sub.hypotheses.empty());
  const auto [dt, dr] = pose_error(sub.hypotheses.front().T_target_source, s.T_true);
  EXPECT_LT(dt, 0.5);
  EXPECT_LT(dr, 3.0);
  // The share of supported points is estimated on the subset, close to the full count.
  EXPECT_NEAR(sub.hypotheses.front().fitness, all.hypotheses.front().fitness, 0.05);
}

TEST(Ransac, PreemptiveSubsetDropsOnlyHypothesesThatCannotBeKept) {
  // Few kept and many validations, so that the bar is up early and most candidates are junk.
  const Synthetic s = make_setup(0.10, 3);
  const PointIndex target(s.target);
  RansacConfig c;
  c.num_hypotheses = 3;
  c.min_iterations = 40'000;
  c.candidate_ratio = 0.1;
  c.preemptive_points = static_cast<int>(s.source.size() / 10);
  RansacConfig full = c;
  full.preemptive_points = 0;
  const RansacResult a = ransac(s.source, target, s.corr, full);
  const RansacResult b = ransac(s.source, target, s.corr, c);
  std::printf("validations %lld, preempted %lld of %lld\n", a.stats.validations, b.stats.preempted,
              b.stats.validations);
  EXPECT_EQ(a.stats.preempted, 0);
  EXPECT_GT(b.stats.preempted, b.stats.validations / 4);
  // What is kept is the same: the same poses with the same full-cloud figures.
  ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size());
  for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
    EXPECT_TRUE(a.hypotheses[i].T_target_source.isApprox(b.hypotheses[i].T_target_source));
    EXPECT_EQ(a.hypotheses[i].fitness, b.hypotheses[i].fitness);
  }
  const auto [dt, dr] = pose_error(b.hypotheses.front().T_target_source, s.T_true);
  EXPECT_LT(dt, 0.5);
  EXPECT_LT(dr, 3.0);
}

// Baek et al. used Open3D's ransac_n; 3 or 4? At a fixed sample budget and a low inlier
// ratio, 3-point samples find the pose more often (w^3 >> w^4). The test prints both rates.
TEST(Ransac, ThreePointSamplesBeatFourAtLowInlierRatio) {
  int ok3 = 0, ok4 = 0;
  const int trials = 8;
  for (int t = 0; t < trials; ++t) {
    const Synthetic s = make_setup(0.06, 100 + static_cast<std::uint64_t>(t));
    const PointIndex target(s.target);
    RansacConfig c3, c4;
    c3.max_iterations = c4.max_iterations = 20000;
    c4.sample_size = 4;
    for (auto [cfg, ok] : {std::pair{&c3, &ok3}, std::pair{&c4, &ok4}}) {
      const RansacResult r = ransac(s.source, target, s.corr, *cfg);
      if (r.hypotheses.empty()) continue;
      const auto [dt, dr] = pose_error(r.hypotheses.front().T_target_source, s.T_true);
      std::printf("  n=%d trial %d: %.2f m %.2f deg, iterations %lld, validations %lld\n",
                  cfg->sample_size, t, dt, dr, r.stats.iterations, r.stats.validations);
      *ok += dt < 0.5 && dr < 3.0;
    }
  }
  std::printf("6%% inliers, 20000 samples: 3-point %d/%d, 4-point %d/%d\n", ok3, trials, ok4,
              trials);
  EXPECT_GE(ok3, ok4);
  EXPECT_GE(ok3, trials * 3 / 4);
}

TEST(Ransac, RejectsBadInputAndHandlesTooFewCorrespondences) {
  const Points pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const PointIndex target(pts);
  EXPECT_THROW(ransac(pts, target, {{0, 7, 0.f}}), std::invalid_argument);
  EXPECT_THROW(ransac(pts, target, {{-1, 0, 0.f}}), std::invalid_argument);
  RansacConfig bad;
  bad.sample_size = 5;
  EXPECT_THROW(ransac(pts, target, {}, bad), std::invalid_argument);
  bad = {};
  bad.confidence = 1.0;
  EXPECT_THROW(ransac(pts, target, {}, bad), std::invalid_argument);
  bad = {};
  bad.preemptive_points = -1;
  EXPECT_THROW(ransac(pts, target, {}, bad), std::invalid_argument);
  bad = {};
  bad.preemptive_sigmas = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ransac(pts, target, {}, bad), std::invalid_argument);
  EXPECT_TRUE(ransac(pts, target, {{0, 0, 0.f}, {1, 1, 0.f}}).hypotheses.empty());
  EXPECT_THROW(ransac({}, target, {}), std::invalid_argument);
}

}  // namespace
}  // namespace adit::registration
