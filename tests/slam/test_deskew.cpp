#include <gtest/gtest.h>

#include <algorithm>

#include "adit/slam/deskew.hpp"
#include "slam_fixtures.hpp"

namespace adit::slam {
namespace {

TEST(Deskew, TwistRoundTrip) {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
  A.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
  A.translation() << 1, 2, 3;
  Eigen::Isometry3d B = A;
  B.linear() = A.linear() * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  B.translation() += A.linear() * Eigen::Vector3d(0.5, 0.02, 0.0);
  const Twist tw = twist_between(A, B, 0.1);
  const Eigen::Isometry3d C = A * twist_exp(tw, 0.1);
  EXPECT_LT((C.matrix() - B.matrix()).norm(), 1e-9);
  EXPECT_NEAR(tw.angular.z(), 0.5, 1e-9);
}

TEST(Deskew, DistortedSimulatedFrameIsUndistortedWithinNoise) {
  // Exact ranges (no noise): deskewed points must match the points seen from the pose at
  // the reference time to well under the VLP-16's 2 cm range noise.
  const auto run = testing::simulate_run("regular_drift", 10, 60, 5, false);
  std::size_t k = 0;
  while (k + 1 < run->times.size() && run->times[k] < 6.0) ++k;  // cruising at 5 m/s
  const PointCloud& f = run->frames[k];
  ASSERT_GT(f.size(), 10000u);
  const double t0 = run->times[k];
  const Eigen::Isometry3d T0 = run->trajectory.at(t0).isometry();
  const Eigen::Isometry3d T1 = run->trajectory.at(t0 + 0.1).isometry();
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : f.points) pts.push_back(p.cast<double>());
  const auto out = deskew(pts, f.time, t0, twist_between(T0, T1, 0.1));
  // Points within 20 m (beyond, the vehicle's 0.3 deg yaw sway, which no constant twist
  // models, moves points by more than the noise).
  double raw = 0, fixed = 0;
  std::vector<double> errors;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].norm() > 20.0) continue;
    const Eigen::Vector3d truth =
        T0.inverse() * (run->trajectory.at(f.time[i]).isometry() * pts[i]);
    raw += (truth - pts[i]).norm();
    fixed += (truth - out[i]).norm();
    errors.push_back((truth - out[i]).norm());
  }
  ASSERT_GT(errors.size(), 10000u);
  raw /= static_cast<double>(errors.size());
  fixed /= static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  EXPECT_GT(raw, 0.15);  // 5 m/s over a 0.1 s sweep: ~0.25 m mean distortion
  // Within the noise (range sigma 0.02 m): the vehicle's roll sway at 3 Hz is not a
  // constant twist, which leaves a few centimetres on the worst points.
  EXPECT_LT(fixed, 0.01);
  EXPECT_LT(errors[errors.size() * 95 / 100], 0.03);
  EXPECT_LT(errors[errors.size() * 99 / 100], 0.05);
}

TEST(Deskew, RejectsMismatchedTimes) {
  EXPECT_THROW(deskew({Eigen::Vector3d::Zero()}, {}, 0.0, Twist{}), std::invalid_argument);
}

}  // namespace
}  // namespace adit::slam
