// ICP and its information matrix on synthetic drifts sampled independently (source and
// target are different random points, each with its own 2 cm noise).
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include "adit/registration/icp.hpp"
#include "tunnel_fixture.hpp"

namespace adit::registration {
namespace {

using test::pose_error;

Eigen::Isometry3d offset(double dx, double dy, double dz, double yaw_deg, double roll_deg = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(roll_deg * std::numbers::pi / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(dx, dy, dz);
  return T;
}

struct Pair {
  test::Scan target;
  test::Scan source;  // in its own frame: world = T_true * source
  Eigen::Isometry3d T_true;
};

Pair make_pair(const test::SyntheticDrift& drift, double s_target, double s_source,
               const Eigen::Isometry3d& T_true, std::uint64_t seed, double density = 20) {
  Pair p;
  p.T_true = T_true;
  p.target = drift.sample(drift.sensor(s_target), 20.0, density, 0.02, seed);
  p.source = test::transform(drift.sample(drift.sensor(s_source), 20.0, density, 0.02, seed + 1),
                             T_true.inverse());
  return p;
}

TEST(Icp, PointToPlaneRecoversOffsetOnCurvedDrift) {
  const test::SyntheticDrift drift(true);
  const Pair p = make_pair(drift, 30.0, 36.0, offset(3, -2, 1, 40, 5), 11);
  const PointIndex target(p.target.points);
  const Eigen::Isometry3d start = p.T_true * offset(0.3, -0.2, 0.1, 3, 1);
  const IcpResult r = align_icp(p.source.points, target, p.target.normals, start);
  const auto [dt, dr] = pose_error(r.T_target_source, p.T_true);
  std::printf("point-to-plane: %d iterations, error %.4f m %.4f deg, rmse %.4f, fitness %.3f\n",
              r.iterations, dt, dr, r.inlier_rmse, r.fitness);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(dt, 0.02);
  EXPECT_LT(dr, 0.2);
  EXPECT_GT(r.fitness, 0.6);
  // Nearest-neighbour distance between independent samples at ~0.22 m spacing.
  EXPECT_LT(r.inlier_rmse, 0.15);
  EXPECT_EQ(r.num_inliers, static_cast<std::size_t>(r.fitness * p.source.points.size() + 0.5));
  EXPECT_TRUE(r.information.weak_directions.empty());
}

TEST(Icp, PointToPointRecoversSmallOffset) {
  const test::SyntheticDrift drift(true);
  const Pair p = make_pair(drift, 30.0, 34.0, offset(-5, 1, 0, -70), 21);
  const PointIndex target(p.target.points);
  IcpConfig cfg;
  cfg.method = IcpMethod::point_to_point;
  cfg.max_iterations = 100;
  const Eigen::Isometry3d start = p.T_true * offset(0.15, 0.1, -0.05, 1.5);
  const IcpResult r = align_icp(p.source.points, target, {}, start, cfg);
  const auto [dt, dr] = pose_error(r.T_target_source, p.T_true);
  std::printf("point-to-point: %d iterations, error %.4f m %.4f deg\n", r.iterations, dt, dr);
  // Point-to-point between independent samples is biased by the sampling (~spacing/3).
  EXPECT_LT(dt, 0.08);
  EXPECT_LT(dr, 0.4);
  EXPECT_GT(r.fitness, 0.6);
}

TEST(Icp, RobustKernelToleratesOutliers) {
  const test::SyntheticDrift drift(true);
  Pair p = make_pair(drift, 30.0, 36.0, offset(1, 1, 0, 10), 31);
  // A third of the source displaced by 0.25 m (a moved object, a second surface): plain
  // least squares is pulled toward it, a robust kernel is not.
  for (std::size_t i = 0; i < p.source.points.size(); i += 3)
    p.source.points[i] += Eigen::Vector3f(0.15f, -0.15f, 0.12f);
  const PointIndex target(p.target.points);
  const Eigen::Isometry3d start = p.T_true * offset(0.05, 0.05, 0.02, 0.5);
  IcpConfig plain;
  plain.max_iterations = 60;
  IcpConfig robust = plain;
  robust.kernel = RobustKernel::cauchy;
  robust.kernel_scale = 0.03;
  const IcpResult a = align_icp(p.source.points, target, p.target.normals, start, plain);
  const IcpResult b = align_icp(p.source.points, target, p.target.normals, start, robust);
  const auto [dta, dra] = pose_error(a.T_target_source, p.T_true);
  const auto [dtb, drb] = pose_error(b.T_target_source, p.T_true);
  std::printf("1/3 outliers: plain %.4f m %.3f deg, cauchy %.4f m %.3f deg\n", dta, dra, dtb, drb);
  EXPECT_LT(dtb, 0.03);
  EXPECT_LT(drb, 0.2);
  EXPECT_LT(dtb, 0.5 * dta);
}

TEST(Icp, MinStepStopsOnceStepsAreTinyAtTheSamePose) {
  // Without the RMSE criterion ICP runs until its steps vanish; a step that moves no point
  // by 1 mm says the pose is settled to well under the 2 cm noise.
  const test::SyntheticDrift drift(true);
  const Pair p = make_pair(drift, 30.0, 36.0, offset(3, -2, 1, 40, 5), 11);
  const PointIndex target(p.target.points);
  const Eigen::Isometry3d start = p.T_true * offset(0.3, -0.2, 0.1, 3, 1);
  IcpConfig full;
  full.relative_rmse = 0;  // only max_iterations ends it
  IcpConfig stepped = full;
  stepped.min_step = 1e-3;
  const IcpResult a = align_icp(p.source.points, target, p.target.normals, start, full);
  const IcpResult b = align_icp(p.source.points, target, p.target.normals, start, stepped);
  std::printf("min_step 0: %d iterations; 1 mm: %d\n", a.iterations, b.iterations);
  EXPECT_TRUE(b.converged);
  EXPECT_LT(b.iterations, a.iterations);
  const auto [dt, dr] = pose_error(b.T_target_source, a.T_target_source);
  EXPECT_LT(dt, 0.005);
  EXPECT_LT(dr, 0.05);
  const auto [et, er] = pose_error(b.T_target_source, p.T_true);
  EXPECT_LT(et, 0.02);
  EXPECT_LT(er, 0.2);
}

TEST(Icp, ResultIndependentOfThreadCount) {
  const test::SyntheticDrift drift(true);
  const Pair p = make_pair(drift, 30.0, 36.0, offset(3, -2, 1, 40), 41);
  const PointIndex target(p.target.points);
  const Eigen::Isometry3d start = p.T_true * offset(0.3, -0.2, 0.1, 3);
  IcpConfig one, two;
  two.num_threads = 2;
  const IcpResult a = align_icp(p.source.points, target, p.target.normals, start, one);
  const IcpResult b = align_icp(p.source.points, target, p.target.normals, start, two);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.num_inliers, b.num_inliers);
  EXPECT_TRUE(a.T_target_source.matrix() == b.T_target_source.matrix());
  EXPECT_TRUE(a.information.matrix == b.information.matrix);
}

TEST(Icp, StraightFeaturelessDriftAxisIsWeakest) {
  const test::SyntheticDrift drift(false, 60.0);
  const Pair p = make_pair(drift, 25.0, 33.0, offset(2, 0.5, 0.2, 15, 2), 51);
  // Perturb the target normals (as estimated normals would be) so that the axis is not
  // trivially exactly unconstrained.
  test::Scan target = p.target;
  std::mt19937_64 rng(7);
  std::normal_distribution<float> N(0.f, 0.03f);
  for (auto& n : target.normals) n = (n + Eigen::Vector3f(N(rng), N(rng), N(rng))).normalized();
  const PointIndex index(target.points);
  const Eigen::Isometry3d start = p.T_true * offset(0.1, 0.1, 0.05, 1);
  const IcpResult r = align_icp(p.source.points, index, target.normals, start);
  const Information& info = r.information;
  std::printf("straight drift eigenvalues:");
  for (int i = 0; i < 6; ++i) std::printf(" %.4g", info.eigenvalues(i));
  std::printf("; weakest %s, margin %.1f\n", pose_axis_name(info.dominant_axis(0)).data(),
              info.weakest_margin());
  // The drift runs along target x: the weakest direction is the x translation.
  EXPECT_EQ(info.dominant_axis(0), PoseAxis::x);
  EXPECT_GT(std::abs(info.eigenvectors(0, 0)), 0.95);
  EXPECT_GE(info.weakest_margin(), 10.0);
  ASSERT_FALSE(info.weak_directions.empty());
  EXPECT_EQ(info.weak_directions.front(), 0);
  // Covariance: the axis is far less certain than the cross-section.
  const Matrix6d cov = info.covariance(r.inlier_rmse);
  EXPECT_GT(cov(0, 0), 10.0 * cov(1, 1));
  EXPECT_GT(cov(0, 0), 10.0 * cov(2, 2));
  // Normalised eigenvalues are shares: within [0, 1].
  EXPECT_GE(info.eigenvalues(0), 0.0);
  EXPECT_LE(info.eigenvalues(5), 2.0 + 1e-9);
  for (int i = 0; i < 6; ++i) EXPECT_LE(info.normalized(i, i), 1.0 + 1e-9);
  // Across the section ICP still converges tightly.
  const Eigen::Isometry3d d = p.T_true.inverse() * r.T_target_source;
  EXPECT_LT(std::hypot(d.translation().y(), d.translation().z()), 0.03);
}

TEST(Icp, NormalisedInformationDoesNotDependOnUnitsOrCount) {
  const test::SyntheticDrift drift(true);
  const Pair p = make_pair(drift, 30.0, 36.0, offset(0, 0, 0, 0), 61);
  const PointIndex target(p.target.points);
  const IcpResult a = align_icp(p.source.points, target, p.target.normals, p.T_true);
  // Same geometry in decimetres (x10) with every second source point.
  Points src10, tgt10;
  for (std::size_t i = 0; i < p.source.points.size(); i += 2)
    src10.push_back(10 * p.source.points[i]);
  for (const auto& q : p.target.points) tgt10.push_back(10 * q);
  const PointIndex target10(tgt10);
  IcpConfig cfg;
  cfg.max_correspondence_distance = 5.0;
  Eigen::Isometry3d T10 = p.T_true;
  T10.translation() *= 10;
  const IcpResult b = align_icp(src10, target10, p.target.normals, T10, cfg);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(a.information.eigenvalues(i), b.information.eigenvalues(i),
                0.05 * a.information.eigenvalues(i) + 1e-3);
  EXPECT_NEAR(b.information.lever.norm(), 10 * a.information.lever.norm(),
              0.05 * b.information.lever.norm());
}

TEST(Icp, RejectsBadInput) {
  const Points tgt = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const PointIndex index(tgt);
  const Normals normals(3, Eigen::Vector3f::UnitZ());
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_THROW(align_icp({}, index, normals, I), std::invalid_argument);
  EXPECT_THROW(align_icp(tgt, index, {}, I), std::invalid_argument);  // plane without normals
  EXPECT_THROW(align_icp(tgt, index, Normals(2, Eigen::Vector3f::UnitZ()), I),
               std::invalid_argument);
  IcpConfig bad;
  bad.max_correspondence_distance = -1;
  EXPECT_THROW(align_icp(tgt, index, normals, I, bad), std::invalid_argument);
  for (const double step : {-1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    IcpConfig bad_step;
    bad_step.min_step = step;
    EXPECT_THROW(align_icp(tgt, index, normals, I, bad_step), std::invalid_argument);
  }
  const Points nan = {{0, 0, std::numeric_limits<float>::quiet_NaN()}};
  EXPECT_THROW(align_icp(nan, index, normals, I), std::invalid_argument);
  EXPECT_THROW(PointIndex(Points{}), std::invalid_argument);
  // Nothing within reach: a normal result with no inliers, not a crash.
  const Points far = {{100, 100, 100}};
  const IcpResult r = align_icp(far, index, normals, I);
  EXPECT_EQ(r.num_inliers, 0u);
  EXPECT_FALSE(r.converged);
}

}  // namespace
}  // namespace adit::registration
