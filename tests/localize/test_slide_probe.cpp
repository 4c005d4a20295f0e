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

// A 4 m wide drift along x, 80 m long, arched roof, nothing else; 0.1 m spacing, 1 cm noise.
std::vector<Eigen::Vector3d> featureless_drift(std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  for (double x = 0; x <= 80.0; x += 0.1)
    test::drift_cross_section([&](double u, double z) {
      pts.emplace_back(x + noise(rng), u + noise(rng), z + noise(rng));
    });
  return pts;
}

}  // namespace

TEST(SlideProbe, AWeakFitWithOneHypothesisGetsItsSlidCompetitor) {
  std::mt19937 rng(5);
  const auto drift = featureless_drift(rng);
  PointCloud map_cloud;
  map_cloud.origin = kGridOrigin;
  for (const auto& p : drift) map_cloud.points.push_back(p.cast<float>());
  const test::SyntheticPackage packed(map_cloud, "slide");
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
