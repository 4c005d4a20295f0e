#include "adit/slam/gravity.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "adit/slam/metrics.hpp"

namespace adit::slam {
namespace {

constexpr double kGravity = 9.81;

// Up in the keyframe's frame at time t (unit), or nothing.
std::optional<Eigen::Vector3d> up_at(const std::vector<ImuSample>& imu, const Trajectory& odo,
                                     const Eigen::Isometry3d& T_world_kf, double t,
                                     const GravityConfig& c) {
  const auto lo = std::lower_bound(imu.begin(), imu.end(), t - 0.5 * c.window_s,
                                   [](const ImuSample& s, double v) { return s.t < v; });
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto it = lo; it != imu.end() && it->t <= t + 0.5 * c.window_s; ++it, ++n) f += it->accel;
  if (n < 3) return std::nullopt;
  f /= n;
  const double h = c.accel_step_s;
  if (t - h < odo.poses.front().t || t + h > odo.poses.back().t) return std::nullopt;
  const Eigen::Vector3d a =
      (interpolate(odo, t + h).translation() - 2 * interpolate(odo, t).translation() +
       interpolate(odo, t - h).translation()) /
      (h * h);
  // f = R^T (a - g) with g = -9.81 up  =>  R^T up = (f - R^T a) / 9.81
  const Eigen::Vector3d up = f - T_world_kf.rotation().transpose() * a;
  if (std::abs(up.norm() / kGravity - 1) > c.max_deviation) return std::nullopt;
  return up.normalized();
}

}  // namespace

std::vector<GravityPrior> gravity_priors(const std::vector<ImuSample>& imu, const Trajectory& odo,
                                         const std::vector<Keyframe>& kfs, const GravityConfig& c) {
  if (!(c.window_s > 0) || !(c.accel_step_s > 0) || !(c.max_deviation > 0))
    throw std::invalid_argument("gravity: window, step and deviation must be > 0");
  if (imu.empty() || odo.poses.size() < 2 || kfs.empty()) return {};
  std::vector<GravityPrior> out;
  for (std::size_t k = 0; k < kfs.size(); ++k)
    if (const auto up = up_at(imu, odo, kfs[k].T_odom_sensor, kfs[k].t, c))
      out.push_back({k, *up, Eigen::Vector3d::UnitZ()});
  Eigen::Vector3d world = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const auto& g : out) {
    if (g.node >= c.reference_keyframes) break;
    world += kfs[g.node].T_odom_sensor.rotation() * g.up_in_node;
    ++n;
  }
  if (n == 0) return {};
  world.normalize();
  for (auto& g : out) g.up_in_world = world;
  return out;
}

}  // namespace adit::slam
