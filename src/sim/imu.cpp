#include "adit/sim/imu.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "adit/sim/random.hpp"

namespace adit::sim {

ImuStream simulate_imu(const SimTrajectory& trajectory, const ImuConfig& c, bool noisy,
                       std::uint64_t seed) {
  const auto& s = trajectory.samples();
  if (s.size() < 3) throw std::invalid_argument("simulate_imu: the trajectory needs 3 samples");
  const double dt = 1.0 / trajectory.rate_hz();
  Random rng(stream_seed(seed, "imu"));
  const auto gauss3 = [&](double sigma) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) v[k] = sigma * rng.normal();
    return v;
  };
  ImuStream out;
  if (noisy) {
    out.gyro_bias0 = gauss3(c.gyro_bias_sigma);
    out.accel_bias0 = gauss3(c.accel_bias_sigma);
  }
  Eigen::Vector3d bg = out.gyro_bias0, ba = out.accel_bias0;
  const double sq = std::sqrt(1.0 / dt);
  const Eigen::Vector3d g = Eigen::Vector3d::UnitZ() * -c.gravity_mps2;
  out.samples.reserve(s.size() - 2);
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    const Eigen::Vector3d a =
        (s[i + 1].position - 2 * s[i].position + s[i - 1].position) / (dt * dt);
    const Eigen::Matrix3d R = s[i].orientation.toRotationMatrix();
    const Eigen::AngleAxisd rel(s[i - 1].orientation.conjugate() * s[i + 1].orientation);
    ImuSample m;
    m.t = s[i].t;
    m.gyro = rel.axis() * rel.angle() / (2 * dt);
    m.accel = R.transpose() * (a - g);
    if (noisy) {
      m.gyro += bg + gauss3(c.gyro_noise_density * sq);
      m.accel += ba + gauss3(c.accel_noise_density * sq);
      bg += gauss3(c.gyro_bias_walk * std::sqrt(dt));
      ba += gauss3(c.accel_bias_walk * std::sqrt(dt));
    }
    out.samples.push_back(m);
  }
  return out;
}

}  // namespace adit::sim
