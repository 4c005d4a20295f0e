// Twin drifts: two copies of one drift, 40 m apart, in one map. A scan of one copy fits the
// other exactly as well, so the only honest answer is `ambiguous` with both places among the
// hypotheses, whichever of the two RANSAC happens to find first.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "synthetic_package.hpp"

using namespace adit;

namespace {

const Eigen::Vector3d kGridOrigin(300000.0, 700000.0, 100.0);
const Eigen::Vector3d kTwinOffset(0.0, 40.0, 0.0);

// Walls, floor and arched roof of a 4 m wide drift along x from 0 to `length`, with a niche,
// a block and a side stub so that places along it differ; spacing `step`, 1 cm noise.
std::vector<Eigen::Vector3d> drift(double length, double step, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  auto add = [&](double x, double y, double z) {
    pts.emplace_back(x + noise(rng), y + noise(rng), z + noise(rng));
  };
  for (double x = 0; x <= length; x += step) {
    const bool niche = x > 12 && x<16, stub = x> 30 && x < 34;
    for (double u = -2.0; u <= 2.0; u += step) {
      add(x, u, 0.0);                                       // floor
      add(x, u, 3.5 + 0.5 * (1 - u * u / 4));               // arched roof
      add(x, 2.0 + (niche ? 1.5 : 0.0), 1.75 + u * 0.875);  // left wall (set back at the niche)
      if (!stub) add(x, -2.0, 1.75 + u * 0.875);            // right wall, open at the stub
    }
  }
  for (double y = -2.0; y >= -8.0; y -= step)  // the stub: a 4 m wide opening, 6 m deep
    for (double h = 0; h <= 3.5; h += step) add(30.0, y, h), add(34.0, y, h);
  for (double z = 0; z <= 2.0; z += step)  // a block by the right wall
    for (double t = 0; t <= 1.0; t += step) add(45.0 + t, -1.2, z), add(45.0, -2.0 + t * 0.8, z);
  return pts;
}

// The map: the drift and its copy kTwinOffset away.
PointCloud twin_map(const std::vector<Eigen::Vector3d>& drift_points) {
  PointCloud map_cloud;
  map_cloud.origin = kGridOrigin;
  for (const auto& p : drift_points) {
    map_cloud.points.push_back(p.cast<float>());
    map_cloud.points.push_back((p + kTwinOffset).cast<float>());
  }
  return map_cloud;
}

// The scan: the first copy within 10 m (horizontally) of T_local_scan's origin, in the
// scan frame.
PointCloud scan_of_first_copy(const std::vector<Eigen::Vector3d>& drift_points,
                              const Eigen::Isometry3d& T_local_scan) {
  PointCloud scan;
  const Eigen::Isometry3d T_scan_local = T_local_scan.inverse();
  for (const auto& p : drift_points)
    if ((p - T_local_scan.translation()).head<2>().norm() < 10.0)
      scan.points.push_back((T_scan_local * p).cast<float>());
  return scan;
}

}  // namespace

TEST(TwinDrifts, AScanOfOneCopyIsAmbiguousWithBothPlacesListed) {
  std::mt19937 rng(11);
  const std::vector<Eigen::Vector3d> a = drift(60.0, 0.1, rng);
  const test::SyntheticPackage packed(twin_map(a), "twins");
  const auto& package = packed.package();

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
    if (!elsewhere) continue;  // printed for comparison: the first search alone may miss one
    EXPECT_FALSE(r.localized);
    EXPECT_EQ(r.reason, localize::Reason::ambiguous);
    EXPECT_TRUE(near_truth && near_twin) << "both copies must be among the hypotheses";
  }
}

// When the descriptor search proposes one copy only (here: one RANSAC hypothesis, no second
// search), its fit looks unique. The drift search, run on fits weaker than
// `drift_recheck_below`, finds the other copy and the answer becomes `ambiguous`.
TEST(TwinDrifts, AFitFoundAloneIsRecheckedAlongTheMapsDrifts) {
  std::mt19937 rng(11);
  const std::vector<Eigen::Vector3d> a = drift(60.0, 0.1, rng);
  const test::SyntheticPackage packed(twin_map(a), "twins-recheck");
  const auto& package = packed.package();

  const PointCloud scan =
      scan_of_first_copy(a, Eigen::Isometry3d(Eigen::Translation3d(32.0, 0.0, 1.5)));

  for (const double recheck : {0.0, 1.0}) {
    localize::LocalizerConfig config;
    config.search_elsewhere = false;
    config.ransac.num_hypotheses = 1;
    config.drift_recheck_below = recheck;
    const localize::Localizer localizer(package, config);
    localize::LocalizeOptions options;
    options.gravity_aligned = true;
    options.max_hypotheses = 1;
    const auto r = localizer.localize(scan, Trajectory{}, options);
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
