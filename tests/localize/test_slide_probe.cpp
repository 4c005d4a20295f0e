// The slide probe: a fit that is weak along a featureless drift's axis is refined again from
// poses shifted along it, so a slid competitor reaches the verdict even when RANSAC proposed
// only one pose.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "synthetic_drift.hpp"
#include "synthetic_package.hpp"

using namespace adit;

namespace {

const Eigen::Vector3d kGridOrigin(300000.0, 700000.0, 100.0);

}  // namespace

TEST(SlideProbe, AWeakFitWithOneHypothesisGetsItsSlidCompetitor) {
  std::mt19937 rng(5);
  const auto drift = test::straight_drift(80.0, rng);  // nothing along it but the rock
  const test::SyntheticPackage packed(test::as_cloud(drift, kGridOrigin), "slide");
  const auto& package = packed.package();

  // 20 m of the drift's middle.
  const Eigen::Vector3d centre(40.0, 0.0, 1.5);
  PointCloud scan;
  for (const auto& p : drift)
    if (std::abs(p.x() - centre.x()) < 10.0) scan.points.push_back((p - centre).cast<float>());

  // RANSAC keeps one pose and there is no second search: only the probe can add a rival
  // (the answer lists one hypothesis; the ratio says how close the next one came).
  for (const bool probe : {true, false}) {
    localize::LocalizerConfig config;
    config.ransac.num_hypotheses = 1;
    config.search_elsewhere = false;
    if (!probe) config.slide_probe_m.clear();
    const localize::Localizer localizer(package, config);
    localize::LocalizeOptions options;
    options.gravity_aligned = true;
    options.max_hypotheses = 1;
    const auto r = localizer.localize(scan, Trajectory{}, options);
    std::printf("slide probe %s: localized=%d reason=%s, %zu hypotheses, ratio %.2f\n",
                probe ? "on" : "off", r.localized,
                std::string(localize::reason_name(r.reason)).c_str(), r.hypotheses.size(),
                r.ambiguity_ratio);
    if (!probe) continue;  // printed for comparison
    EXPECT_FALSE(r.localized);
    EXPECT_EQ(r.reason, localize::Reason::ambiguous);
    EXPECT_GT(r.ambiguity_ratio, 0.85);
  }
}
