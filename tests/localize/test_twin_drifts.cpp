// Twin drifts: two copies of one drift, 40 m apart, in one map. A scan of one copy fits the
// other exactly as well, so the only honest answer is `ambiguous` with both places among the
// hypotheses, whichever of the two RANSAC happens to find first.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "synthetic_package.hpp"
#include "twin_drift.hpp"

using namespace adit;

using test::kGridOrigin;
using test::kTwinOffset;
using test::scan_of_first_copy;
using test::twin_map;

namespace {

// One drift (the same every run) and the map that holds it twice.
struct Twins {
  explicit Twins(const std::string& name) : drift(make_drift()), packed(twin_map(drift), name) {}
  static std::vector<Eigen::Vector3d> make_drift() {
    std::mt19937 rng(11);
    return test::drift(60.0, 0.1, rng);
  }
  const std::shared_ptr<const map::MapPackage>& package() const { return packed.package(); }

  std::vector<Eigen::Vector3d> drift;
  test::SyntheticPackage packed;
};

// A gravity-aligned localization whose descriptor search keeps a single hypothesis (one
// RANSAC, one hypothesis), so that its fit looks unique unless a check finds the other copy.
localize::LocalizationResult single_fit(const std::shared_ptr<const map::MapPackage>& package,
                                        const PointCloud& scan, localize::LocalizerConfig config) {
  config.search_elsewhere = false;
  config.ransac.num_hypotheses = 1;
  const localize::Localizer localizer(package, config);
  localize::LocalizeOptions options;
  options.gravity_aligned = true;
  options.max_hypotheses = 1;
  return localizer.localize(scan, Trajectory{}, options);
}

}  // namespace

TEST(TwinDrifts, AScanOfOneCopyIsAmbiguousWithBothPlacesListed) {
  const Twins twins("twins");
  const std::vector<Eigen::Vector3d>& a = twins.drift;
  const auto& package = twins.package();

  // The scan: the first copy within 10 m of x = 32 (the stub and the niche's end), seen
  // from a frame turned by 30 degrees.
  const Eigen::Vector3d centre(32.0, 0.0, 1.5);
  Eigen::Isometry3d T_local_scan = Eigen::Isometry3d::Identity();
  T_local_scan.linear() = Eigen::AngleAxisd(30.0 * M_PI / 180, Eigen::Vector3d::UnitZ()).matrix();
  T_local_scan.translation() = centre;
  const PointCloud scan = scan_of_first_copy(a, T_local_scan);
  ASSERT_GT(scan.size(), 5000u);

  for (const bool elsewhere : {true, false}) {
    localize::LocalizerConfig config;
    config.search_elsewhere = elsewhere;
    const localize::Localizer localizer(package, config);
    localize::LocalizeOptions options;
    options.gravity_aligned = true;
    const auto r = localizer.localize(scan, Trajectory{}, options);
    // Positions in the map frame of the true place and of its twin.
    const Eigen::Vector3d truth = kGridOrigin + centre - package->origin();
    bool near_truth = false, near_twin = false;
    for (const auto& h : r.hypotheses) {
      near_truth |= (h.T_map_scan.translation() - truth).norm() < 0.3;
      near_twin |= (h.T_map_scan.translation() - truth - kTwinOffset).norm() < 0.3;
    }
    std::printf(
        "search_elsewhere=%d: localized=%d reason=%s ratio %.2f, %zu hypotheses, "
        "truth %s, twin %s\n",
        elsewhere, r.localized, std::string(localize::reason_name(r.reason)).c_str(),
        r.ambiguity_ratio, r.hypotheses.size(), near_truth ? "listed" : "missing",
        near_twin ? "listed" : "missing");
    // Either way: the second RANSAC or the look-alike check lists both.
    EXPECT_FALSE(r.localized);
    EXPECT_EQ(r.reason, localize::Reason::ambiguous);
    EXPECT_TRUE(near_truth && near_twin) << "both copies must be among the hypotheses";
  }
}

// When the descriptor search proposes one copy only (here: one RANSAC hypothesis, no second
// search, no look-alike check), its fit looks unique. The drift search, run on fits weaker than
// `drift_recheck_below`, finds the other copy and the answer becomes `ambiguous`.
TEST(TwinDrifts, AFitFoundAloneIsRecheckedAlongTheMapsDrifts) {
  const Twins twins("twins-recheck");
  const std::vector<Eigen::Vector3d>& a = twins.drift;
  const auto& package = twins.package();

  const PointCloud scan =
      scan_of_first_copy(a, Eigen::Isometry3d(Eigen::Translation3d(32.0, 0.0, 1.5)));

  for (const double recheck : {0.0, 1.0}) {
    localize::LocalizerConfig config;
    config.drift_recheck_below = recheck;
    config.look_alikes.enabled = false;
    const auto r = single_fit(package, scan, config);
    std::printf("drift_recheck_below=%.1f: localized=%d reason=%s ratio %.2f\n", recheck,
                r.localized, std::string(localize::reason_name(r.reason)).c_str(),
                r.ambiguity_ratio);
    if (recheck == 0.0) {
      EXPECT_TRUE(r.localized) << "one hypothesis alone looks unique: " << r.detail;
      continue;
    }
    EXPECT_FALSE(r.localized);
    EXPECT_EQ(r.reason, localize::Reason::ambiguous) << r.detail;
    EXPECT_GT(r.ambiguity_ratio, 0.85);
  }
}

// The same single fit, without the drift search's recheck: before it is called unique, the
// map is asked where else the place it found looks alike, and its copy 40 m away, refined
// from where it would put the scan, competes with it.
TEST(TwinDrifts, AFitAboutToBeCalledUniqueMeetsTheMapsCopyOfItsPlace) {
  const Twins twins("twins-copies");
  const std::vector<Eigen::Vector3d>& a = twins.drift;
  const auto& package = twins.package();
  const Eigen::Vector3d centre(32.0, 0.0, 1.5);
  const PointCloud scan = scan_of_first_copy(a, Eigen::Isometry3d(Eigen::Translation3d(centre)));
  const Eigen::Vector3d truth = kGridOrigin + centre - package->origin();

  for (const bool copies : {false, true}) {
    localize::LocalizerConfig config;
    config.drift_recheck_below = 0.0;
    config.look_alikes.enabled = copies;
    const auto r = single_fit(package, scan, config);
    ASSERT_EQ(r.hypotheses.size(), 1u);
    const Eigen::Vector3d best = r.hypotheses.front().T_map_scan.translation();
    const bool on_a_copy = (best - truth).norm() < 0.3 || (best - truth - kTwinOffset).norm() < 0.3;
    std::printf("look_alikes=%d: localized=%d reason=%s ratio %.2f, best on a copy: %d\n", copies,
                r.localized, std::string(localize::reason_name(r.reason)).c_str(),
                r.ambiguity_ratio, on_a_copy);
    EXPECT_TRUE(on_a_copy);
    if (!copies) {
      EXPECT_TRUE(r.localized) << "one hypothesis alone looks unique: " << r.detail;
      continue;
    }
    EXPECT_FALSE(r.localized);
    EXPECT_EQ(r.reason, localize::Reason::ambiguous) << r.detail;
    EXPECT_GT(r.ambiguity_ratio, 0.85);
  }
}
