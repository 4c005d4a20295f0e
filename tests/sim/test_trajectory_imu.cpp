// Trajectories are smooth and of the requested speed; the IMU integrates back to them.

#include <gtest/gtest.h>

#include <cmath>

#include "adit/sim/imu.hpp"
#include "adit/sim/trajectory.hpp"

namespace adit::sim {
namespace {

std::vector<std::vector<Eigen::Vector3d>> l_shaped_legs() {
  return {{{0, 0, 0}, {20, 0, 0}, {20, 15, -1.5}}, {{20, 15, -1.5}, {20, 5, -0.5}}};
}

TEST(SimTrajectory, WalkingSpeedAndVehicleSpeed) {
  for (const bool vehicle : {false, true}) {
    const MotionConfig m = vehicle ? vehicle_motion() : walking_motion();
    const SimTrajectory t = make_trajectory(l_shaped_legs(), m, 10.0, 3);
    EXPECT_DOUBLE_EQ(t.start(), 10.0);
    double vmax = 0;
    const auto& s = t.samples();
    for (std::size_t i = 1; i < s.size(); ++i)
      vmax = std::max(vmax, (s[i].position - s[i - 1].position).norm() * t.rate_hz());
    if (vehicle) {
      EXPECT_GT(vmax, 3.0);
      EXPECT_LT(vmax, 8.0);
    } else {
      EXPECT_GT(vmax, 1.0);
      EXPECT_LT(vmax, 1.6);
    }
    // It ends at the last leg's end, at the sensor height.
    EXPECT_NEAR((s.back().position - Eigen::Vector3d(20, 5, -0.5 + m.height_m)).norm(), 0, 0.05);
  }
}

TEST(Imu, NoiseFreeImuIntegratesToTheTrajectory) {
  const SimTrajectory t = make_trajectory(l_shaped_legs(), walking_motion(), 0.0, 3);
  const ImuStream imu = simulate_imu(t, ImuConfig{}, false, 1);
  ASSERT_EQ(imu.samples.size(), t.samples().size() - 2);
  // At rest the accelerometer reads +g (specific force), the gyro zero.
  EXPECT_NEAR(imu.samples[10].accel.norm(), 9.80665, 1e-3);
  EXPECT_NEAR(imu.samples[10].gyro.norm(), 0.0, 1e-6);
  // Integrate gyro and accelerometer from the first sample.
  const double dt = 1.0 / t.rate_hz();
  const auto& s = t.samples();
  Eigen::Quaterniond q = s[1].orientation;
  Eigen::Vector3d p = s[1].position, v = (s[2].position - s[0].position) / (2 * dt);
  for (std::size_t i = 0; i + 1 < imu.samples.size(); ++i) {
    const ImuSample& m = imu.samples[i];
    const Eigen::Vector3d a = q * m.accel + Eigen::Vector3d(0, 0, -9.80665);
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    const Eigen::Vector3d w = m.gyro * dt;
    if (w.norm() > 0) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()));
    q.normalize();
  }
  const Pose& end = s[s.size() - 2];
  EXPECT_LT(q.angularDistance(end.orientation), 1.0 * M_PI / 180.0);
  EXPECT_LT((p - end.position).norm(), 0.5);  // dead reckoning over ~40 s, 45 m
}

TEST(Imu, NoiseAndBiasAsConfigured) {
  const SimTrajectory t = make_trajectory(l_shaped_legs(), walking_motion(), 0.0, 3);
  const ImuConfig c;
  const ImuStream clean = simulate_imu(t, c, false, 1);
  const ImuStream noisy = simulate_imu(t, c, true, 1);
  EXPECT_GT(noisy.gyro_bias0.norm(), 0.0);
  double sum = 0, sum2 = 0;
  const std::size_t n = 150;  // the first 0.75 s: at rest, bias nearly constant
  for (std::size_t i = 0; i < n; ++i) {
    const double e = noisy.samples[i].gyro.x() - clean.samples[i].gyro.x();
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, noisy.gyro_bias0.x(), 4 * sd / std::sqrt(double(n)) + 1e-4);
  EXPECT_NEAR(sd, c.gyro_noise_density * std::sqrt(t.rate_hz()),
              0.3 * c.gyro_noise_density * std::sqrt(t.rate_hz()));
}

}  // namespace
}  // namespace adit::sim
