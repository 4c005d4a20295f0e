// measure_surface: spacing and noise of clouds whose spacing and noise are known, on a plane
// and on a drift-sized cylinder, seeded; and what it refuses to measure.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "adit/registration/surface_stats.hpp"

namespace reg = adit::registration;
using reg::Points;

namespace {

// A plane z = z0 sampled on a jittered grid `spacing` apart, with Gaussian noise along z.
Points plane(std::uint32_t seed, double size, double spacing, double sigma, double z0 = 0.1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> jitter(-0.2 * spacing, 0.2 * spacing);
  Points p;
  for (double x = 0; x < size; x += spacing)
    for (double y = 0; y < size; y += spacing)
      p.emplace_back(float(x + jitter(rng)), float(y + jitter(rng)), float(z0 + noise(rng)));
  return p;
}

// A drift-sized cylinder (radius r along x) with radial noise.
Points cylinder(std::uint32_t seed, double r, double length, double spacing, double sigma) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  Points p;
  const int around = int(2 * std::numbers::pi * r / spacing);
  for (double x = 0; x < length; x += spacing)
    for (int k = 0; k < around; ++k) {
      const double a = 2 * std::numbers::pi * k / around, rr = r + noise(rng);
      p.emplace_back(float(x), float(rr * std::cos(a)), float(rr * std::sin(a)));
    }
  return p;
}

reg::SurfaceStats measure(const Points& p) {
  return reg::measure_surface(reg::PointIndex(p));
}

}  // namespace

TEST(SurfaceStats, PlaneSpacingAndNoiseAreRecoveredAcrossNoiseLevels) {
  for (const double sigma : {0.01, 0.02, 0.03, 0.05}) {
    SCOPED_TRACE(sigma);
    const auto s = measure(plane(7, 12.0, 0.2, sigma));
    EXPECT_GT(s.samples, 3000);
    EXPECT_NEAR(s.spacing_m, 0.2, 0.04);
    EXPECT_GT(s.noise_samples, s.samples * 9 / 10);
    EXPECT_NEAR(s.noise_m, sigma, 0.15 * sigma);  // the plane's own fit adds ~1/k of sigma^2
    EXPECT_GT(s.noise_p90_m, s.noise_m);          // |r| p90 = 1.64 sigma for a Gaussian
  }
}

TEST(SurfaceStats, SparseCloudsWidenTheRadiusAndStillMeasure) {
  const auto s = measure(plane(3, 20.0, 0.4, 0.03));
  EXPECT_NEAR(s.spacing_m, 0.4, 0.08);
  EXPECT_NEAR(s.radius_m, 2.5 * s.spacing_m, 1e-9);
  EXPECT_NEAR(s.noise_m, 0.03, 0.006);
}

TEST(SurfaceStats, ADriftsCurvatureCountsAsAFewMillimetres) {
  // r = 2.2 m, 0.2 m apart: a plane over a 0.5 m disc sits E[x^2] / 2r = 14 mm off the
  // centre point across the drift, as a map point's plane sits off a true scan point.
  for (const double sigma : {0.01, 0.03}) {
    SCOPED_TRACE(sigma);
    const auto s = measure(cylinder(5, 2.2, 20.0, 0.2, sigma));
    EXPECT_NEAR(s.spacing_m, 0.2, 0.03);
    EXPECT_GT(s.noise_m, sigma);
    EXPECT_LT(s.noise_m, sigma + 0.015);
  }
}

TEST(SurfaceStats, ThinningASurfaceOnACellBoundaryWidensItsNoise) {
  // At z = 0 the 0.2 m cells split the plane's noise in two layers, and each keeps the points
  // nearest its centre: the cloud that verification sees is noisier, and is measured so.
  const auto on_boundary = reg::measure_thinned(plane(11, 10.0, 0.05, 0.02, 0.0), 0.2);
  const auto mid_cell = reg::measure_thinned(plane(11, 10.0, 0.05, 0.02, 0.1), 0.2);
  EXPECT_GT(on_boundary.noise_m, 1.3 * mid_cell.noise_m);
}

TEST(SurfaceStats, ThinningToACellMeasuresAtThatCell) {
  const Points dense = plane(11, 10.0, 0.05, 0.02);
  const auto raw = measure(dense);
  const auto thinned = reg::measure_thinned(dense, 0.2);
  EXPECT_NEAR(raw.spacing_m, 0.05, 0.01);
  EXPECT_GT(thinned.spacing_m, 0.12);  // one point per 0.2 m cell, nearest to its centre
  EXPECT_LT(thinned.spacing_m, 0.25);
  EXPECT_NEAR(thinned.noise_m, 0.02, 0.004);  // thinning keeps points: their noise stays
}

TEST(SurfaceStats, DuplicatesAreNotNeighbours) {
  Points p = plane(2, 6.0, 0.2, 0.01);
  const Points copy = p;
  p.insert(p.end(), copy.begin(), copy.end());
  EXPECT_NEAR(measure(p).spacing_m, 0.2, 0.04);
}

TEST(SurfaceStats, LinesAndTinyCloudsGiveNoNoiseFigure) {
  Points line;
  for (int i = 0; i < 500; ++i) line.emplace_back(0.01f * i, 0.f, 0.f);
  const auto s = measure(line);
  EXPECT_NEAR(s.spacing_m, 0.01, 1e-4);
  EXPECT_EQ(s.noise_samples, 0);  // a scan ring or an edge is not a surface
  EXPECT_EQ(s.noise_m, 0.0);
  EXPECT_EQ(reg::measure_thinned({Eigen::Vector3f::Zero()}, 0.2).samples, 0);
  EXPECT_EQ(reg::measure_thinned({}, 0.2).samples, 0);
}

TEST(SurfaceStats, SameCloudSameFiguresAndFitSigmaCombinesResiduals) {
  const Points p = plane(9, 10.0, 0.2, 0.03);
  const auto a = measure(p), b = measure(p);
  EXPECT_EQ(a.spacing_m, b.spacing_m);
  EXPECT_EQ(a.noise_m, b.noise_m);
  reg::SurfaceStats x, y;  // each cloud's residual holds its noise twice, a fit's once
  x.residual_m = 0.03;
  y.residual_m = 0.04;
  EXPECT_NEAR(reg::fit_sigma(x, y), std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2), 1e-12);
}

TEST(SurfaceStats, FineToCoarseResidualHoldsTwoPointsNoise) {
  // Fine points of a noisy plane against a coarse subset with exact normals: each residual is
  // the difference of two points' noise, sigma * sqrt(2); a coarse point is not its own.
  const Points fine = plane(4, 12.0, 0.1, 0.02);
  Points coarse;
  for (std::size_t i = 0; i < fine.size(); i += 25) coarse.push_back(fine[i]);
  const reg::Normals up(coarse.size(), Eigen::Vector3f::UnitZ());
  reg::SurfaceStats s;
  reg::measure_residual(fine, reg::PointIndex(coarse), up, 0.75, s);
  EXPECT_GT(s.residual_samples, 10000);
  EXPECT_NEAR(s.residual_m, 0.02 * std::sqrt(2.0), 0.004);
  reg::SurfaceStats far;  // no coarse point within 1 cm: nothing measured
  reg::measure_residual(fine, reg::PointIndex(coarse), up, 0.01, far);
  EXPECT_LT(far.residual_samples, 100);
}

TEST(SurfaceStats, CoreSigmaSeesThroughHalfDust) {
  // Half the residuals a half-normal of sigma 2.5 cm, half uniform over the 0.3 m window (dust
  // near the walls): the median would say ~5.6 cm, the core says 2.5.
  std::mt19937 rng(3);
  std::normal_distribution<float> surface(0.f, 0.025f);
  std::uniform_real_distribution<float> dust(0.f, 0.3f);
  std::bernoulli_distribution is_dust(0.5);
  std::vector<float> r;
  for (int i = 0; i < 4000; ++i) r.push_back(is_dust(rng) ? dust(rng) : std::abs(surface(rng)));
  EXPECT_NEAR(reg::core_sigma(r, 0.3, 0.03), 0.025, 0.003);
  std::vector<float> clean;
  for (int i = 0; i < 4000; ++i) clean.push_back(std::abs(surface(rng)));
  EXPECT_NEAR(reg::core_sigma(clean, 0.3, 0.03), 0.025, 0.002);
  EXPECT_EQ(reg::core_sigma({0.01f, 0.02f}, 0.3, 0.03), 0.0);  // too few to say
}
