// Fine ICP's robust kernel: dust hanging just above the floor lies within the fine
// correspondence distance of the floor and, in plain least squares, pulls the scan down
// (simulated iPad scans are about half dust; two held-out ones were localized 0.12-0.14 m
// too low). With the default Cauchy kernel the floor decides the height.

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

TEST(FineIcpKernel, DustAboveTheFloorDoesNotPullTheScanDown) {
  std::mt19937 rng(9);
  const auto drift = test::straight_drift(60.0, rng);
  const test::SyntheticPackage packed(test::as_cloud(drift, kGridOrigin), "dust");

  // 20 m of the drift's middle, and as much dust again as there is floor: a layer 0.15 to
  // 0.3 m above it, across the drift.
  const Eigen::Vector3d centre(30.0, 0.0, 1.5);
  PointCloud scan;
  std::size_t floor_points = 0;
  for (const auto& p : drift)
    if (std::abs(p.x() - centre.x()) < 10.0) {
      scan.points.push_back((p - centre).cast<float>());
      floor_points += p.z() < 0.05;
    }
  std::uniform_real_distribution<double> along(-10.0, 10.0), across(-1.9, 1.9), up(0.15, 0.3);
  for (std::size_t i = 0; i < floor_points; ++i)
    scan.points.push_back(
        (Eigen::Vector3d(along(rng), across(rng), up(rng) - centre.z())).cast<float>());

  // The axis is unobservable, so the answer is not `localized`; its height and lateral
  // position are.
  const auto height_error = [&](const localize::LocalizerConfig& config) {
    localize::LocalizeOptions options;
    options.gravity_aligned = true;
    const auto r = localize::Localizer(packed.package(), config).localize(scan, {}, options);
    EXPECT_FALSE(r.hypotheses.empty()) << r.detail;
    const Eigen::Vector3d t =
        packed.package()->origin() + r.T_map_scan.translation() - (kGridOrigin + centre);
    std::printf("kernel %d: %s, dy %.3f m, dz %.3f m\n", static_cast<int>(config.icp_fine_kernel),
                std::string(localize::reason_name(r.reason)).c_str(), t.y(), t.z());
    EXPECT_LT(std::abs(t.y()), 0.05);
    return std::abs(t.z());
  };
  const localize::LocalizerConfig robust;
  ASSERT_EQ(robust.icp_fine_kernel, registration::RobustKernel::cauchy);
  localize::LocalizerConfig plain;
  plain.icp_fine_kernel = registration::RobustKernel::none;
  const double dz_robust = height_error(robust);
  const double dz_plain = height_error(plain);
  EXPECT_LT(dz_robust, 0.03);
  EXPECT_GT(dz_plain, 2 * dz_robust);  // the dust does pull plain least squares
}
