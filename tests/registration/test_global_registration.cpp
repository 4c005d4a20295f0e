// Acceptance: global registration of independently sampled scans of a synthetic drift with
// distinguishing structure, from random 6-DoF transforms (issue 3).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "adit/registration/global_registration.hpp"
#include "tunnel_fixture.hpp"

namespace adit::registration {
namespace {

using test::pose_error;

constexpr double kRange = 20.0;    // m, scan radius
constexpr double kDensity = 30.0;  // points / m^2
constexpr double kNoise = 0.02;    // m per axis

double overlap(const Points& world_source, const Eigen::Vector3d& target_sensor) {
  std::size_t in = 0;
  for (const auto& p : world_source) in += (p.cast<double>() - target_sensor).norm() <= kRange;
  return static_cast<double>(in) / static_cast<double>(world_source.size());
}

TEST(GlobalRegistration, SyntheticDriftRandomTransforms) {
  const test::SyntheticDrift drift(true);
  const Eigen::Vector3d target_sensor = drift.sensor(32.0);
  const test::Scan target = drift.sample(target_sensor, kRange, kDensity, kNoise, 1000);
  GlobalRegistrationConfig cfg;
  cfg.num_threads = 2;
  Viewpoints tv;
  tv.positions = {target_sensor.cast<float>()};
  const PreparedCloud prepared = prepare_cloud(target.points, tv, true, cfg);

  std::mt19937_64 rng(2026);
  const int trials = 40;
  int ok = 0;
  for (int t = 0; t < trials; ++t) {
    // Separations chosen for 60-70% overlap (asserted below).
    const double s = 32.0 + (t % 2 == 0 ? 11.5 : -15.0);
    const test::Scan world = drift.sample(drift.sensor(s), kRange, kDensity, kNoise, 2000 + t);
    const double ov = overlap(world.points, target_sensor);
    ASSERT_GE(ov, 0.6) << "trial " << t;
    ASSERT_LE(ov, 0.7) << "trial " << t;
    const Eigen::Isometry3d T_true = test::random_transform(rng, 20.0, 50.0);
    const test::Scan source = test::transform(world, T_true.inverse());
    Viewpoints sv;
    sv.positions = {(T_true.inverse() * drift.sensor(s)).cast<float>()};
    const PreparedCloud ps = prepare_cloud(source.points, sv, false, cfg);
    const GlobalRegistrationResult r = register_prepared(ps, prepared, cfg);
    double dt = 1e9, dr = 1e9;
    if (r.found()) std::tie(dt, dr) = pose_error(r.best().refined.T_target_source, T_true);
    const bool good = dt < 0.05 && dr < 0.5;
    ok += good;
    std::printf(
        "trial %2d overlap %.2f: %s err %.3f m %.3f deg, corr %zu, ransac it %lld val %lld,"
        " tight %.3f rmse %.3f, ambiguity %.2f, %.2f s\n",
        t, ov, good ? "ok  " : "FAIL", dt, dr, r.correspondences, r.ransac.iterations,
        r.ransac.validations, r.found() ? r.best().refined.fitness : 0.0,
        r.found() ? r.best().refined.inlier_rmse : 0.0, r.ambiguity_ratio,
        r.times.total + ps.times.total);
  }
  const double rate = static_cast<double>(ok) / trials;
  std::printf("synthetic drift global registration: %d/%d = %.1f%% within 5 cm / 0.5 deg\n", ok,
              trials, 100 * rate);
  // Issue 3: >= 95%. The failures this guards against are slides of 8-35 m along this
  // constant-curvature, constant-grade drift (see GlobalRegistrationConfig::ransac).
  EXPECT_GE(rate, 0.95);
}

TEST(GlobalRegistration, ConvenienceMatchesPreparedAndTimesStages) {
  const test::SyntheticDrift drift(true);
  const test::Scan target = drift.sample(drift.sensor(30.0), kRange, kDensity, kNoise, 7);
  const test::Scan world = drift.sample(drift.sensor(42.0), kRange, kDensity, kNoise, 8);
  std::mt19937_64 rng(9);
  const Eigen::Isometry3d T_true = test::random_transform(rng, 20.0, 50.0);
  const test::Scan source = test::transform(world, T_true.inverse());
  Viewpoints sv, tv;  // no viewpoints: normals toward the drift's interior
  const GlobalRegistrationResult r = register_global(source.points, sv, target.points, tv);
  ASSERT_TRUE(r.found());
  const auto [dt, dr] = pose_error(r.best().refined.T_target_source, T_true);
  std::printf(
      "interior-oriented: %.3f m %.3f deg; times: downsample %.3f normals %.3f fpfh %.3f "
      "index %.3f matching %.3f ransac %.3f screening %.3f icp %.3f total %.3f s\n",
      dt, dr, r.times.downsample, r.times.normals, r.times.fpfh, r.times.feature_index,
      r.times.matching, r.times.ransac, r.times.screening, r.times.icp, r.times.total);
  EXPECT_LT(dt, 0.05);
  EXPECT_LT(dr, 0.5);
  for (double x : {r.times.downsample, r.times.normals, r.times.fpfh, r.times.matching,
                   r.times.ransac, r.times.screening, r.times.icp})
    EXPECT_GT(x, 0.0);
  EXPECT_GE(r.times.total, r.times.ransac + r.times.screening + r.times.icp);
  for (std::size_t i = 1; i < r.candidates.size(); ++i)
    EXPECT_GE(r.candidates[i - 1].tight_fitness, r.candidates[i].tight_fitness);
}

TEST(GlobalRegistration, RejectsTargetWithoutFeatureIndex) {
  const test::SyntheticDrift drift(true);
  const test::Scan scan = drift.sample(drift.sensor(30.0), 10.0, 10.0, kNoise, 3);
  Viewpoints v;
  v.positions = {drift.sensor(30.0).cast<float>()};
  const GlobalRegistrationConfig cfg;
  const PreparedCloud a = prepare_cloud(scan.points, v, false, cfg);
  EXPECT_THROW(register_prepared(a, a, cfg), std::invalid_argument);
  EXPECT_THROW(prepare_cloud({}, v, true, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace adit::registration
