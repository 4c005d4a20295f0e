// The point-to-plane sums both ICPs accumulate, and the robust kernels that weigh them.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adit/registration/point_to_plane.hpp"

using namespace adit::registration;

TEST(RobustKernel, WeightsAreOneAtZeroAndFallWithTheResidual) {
  const double k = 0.1;
  for (const RobustKernel kernel : {RobustKernel::huber, RobustKernel::cauchy, RobustKernel::tukey,
                                    RobustKernel::geman_mcclure}) {
    EXPECT_DOUBLE_EQ(kernel_weight(kernel, k, 0.0), 1.0);
    double last = 1.0;
    for (double r = 0.02; r < 0.3; r += 0.02) {
      const double w = kernel_weight(kernel, k, r);
      EXPECT_LE(w, last + 1e-12) << static_cast<int>(kernel) << " at " << r;
      EXPECT_DOUBLE_EQ(w, kernel_weight(kernel, k, -r));  // symmetric
      last = w;
    }
  }
  EXPECT_DOUBLE_EQ(kernel_weight(RobustKernel::none, k, 5.0), 1.0);
  EXPECT_DOUBLE_EQ(kernel_weight(RobustKernel::tukey, k, 0.1), 0.0);
  EXPECT_NEAR(kernel_weight(RobustKernel::cauchy, k, 0.1), 0.5, 1e-12);
  EXPECT_NEAR(kernel_weight(RobustKernel::geman_mcclure, k, 0.1), 0.25, 1e-12);
  EXPECT_NEAR(kernel_weight(RobustKernel::huber, k, 0.2), 0.5, 1e-12);
}

TEST(PlaneSums, PartsAddUpToOnePassAndAFloorLeavesThreeDirectionsFree) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0), noise(-0.02, 0.02);
  const Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  PlaneSums whole, a, b;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d rp(u(rng), u(rng), 0.0);
    const double r = noise(rng);
    const double w = kernel_weight(RobustKernel::cauchy, 0.05, r);
    whole.add(rp, normal, r, w);
    (i % 2 ? a : b).add(rp, normal, r, w);
  }
  a += b;
  EXPECT_EQ(a.n, whole.n);
  EXPECT_LT((a.H - whole.H).norm(), 1e-9 * whole.H.norm());
  EXPECT_LT((a.g - whole.g).norm(), 1e-9 * (1 + whole.g.norm()));
  EXPECT_NEAR(a.sum_r2, whole.sum_r2, 1e-12);

  // A floor fixes height, roll and pitch: x, y and yaw stay free.
  const Information info = whole.information(InformationConfig{});
  EXPECT_EQ(info.residuals, 400u);
  EXPECT_EQ(info.weak_directions.size(), 3u);

  // add_point counts a correspondence's moments without touching the linear system.
  PlaneSums moments;
  moments.add_point(Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(moments.n, 1u);
  EXPECT_TRUE(moments.H.isZero());
  EXPECT_DOUBLE_EQ(moments.sum_rp.z(), 3.0);
}
