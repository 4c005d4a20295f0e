#include "adit/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "adit/sim/layout.hpp"
#include "adit/sim/random.hpp"

namespace adit::sim {
namespace {
constexpr double kDeg = M_PI / 180.0;

// Resample at 0.1 m and round the corners with a moving average (ends kept).
std::vector<Eigen::Vector3d> round_corners(const std::vector<Eigen::Vector3d>& leg, double radius) {
  const double len = path_length(leg);
  const double step = 0.1;
  const int n = std::max(2, static_cast<int>(std::ceil(len / step)) + 1);
  std::vector<Eigen::Vector3d> pts(n);
  for (int i = 0; i < n; ++i) pts[i] = point_at(leg, len * i / (n - 1)).position;
  const int w = static_cast<int>(radius / step);
  std::vector<Eigen::Vector3d> out(n);
  for (int i = 0; i < n; ++i) {
    const int k = std::min({w, i, n - 1 - i});
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int j = -k; j <= k; ++j) sum += pts[i + j];
    out[i] = sum / (2 * k + 1);
  }
  return out;
}

double heading_at(const std::vector<Eigen::Vector3d>& path, double s, double* grade) {
  const double len = path_length(path);
  const Eigen::Vector3d a = point_at(path, std::max(0.0, s - 0.5)).position;
  const Eigen::Vector3d b = point_at(path, std::min(len, s + 0.5)).position;
  const Eigen::Vector3d d = b - a;
  const double h = std::hypot(d.x(), d.y());
  if (grade) *grade = h > 1e-9 ? d.z() / h : 0.0;
  return std::atan2(d.y(), d.x());
}

std::vector<double> gaussian_smooth(const std::vector<double>& x, double sigma_samples) {
  if (sigma_samples < 0.5) return x;
  const int r = static_cast<int>(std::ceil(3 * sigma_samples));
  std::vector<double> kernel(2 * r + 1);
  for (int j = -r; j <= r; ++j)
    kernel[j + r] = std::exp(-0.5 * j * j / (sigma_samples * sigma_samples));
  std::vector<double> out(x.size());
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i) {
    double sum = 0, wsum = 0;
    for (int j = -r; j <= r; ++j) {
      const int k = std::clamp(i + j, 0, n - 1);  // hold the ends
      sum += kernel[j + r] * x[k];
      wsum += kernel[j + r];
    }
    out[i] = sum / wsum;
  }
  return out;
}
}  // namespace

MotionConfig walking_motion() {
  return {};
}

MotionConfig vehicle_motion() {
  MotionConfig m;
  m.speed_mps = 5.0;
  m.accel_mps2 = 1.0;
  m.height_m = 2.4;
  m.pitch_follow = 1.0;
  m.sway_m = 0.0;
  m.bob_m = 0.01;
  m.step_hz = 3.0;
  m.sway_yaw_deg = 0.3;
  m.sway_roll_deg = 0.5;
  m.turn_rate_dps = 30.0;
  m.corner_radius_m = 4.0;
  m.smoothing_s = 0.3;
  return m;
}

Eigen::Isometry3d Pose::isometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = orientation.toRotationMatrix();
  T.translation() = position;
  return T;
}

SimTrajectory::SimTrajectory(std::vector<Pose> samples, double rate_hz)
    : samples_(std::move(samples)), rate_hz_(rate_hz) {
  if (samples_.empty()) throw std::invalid_argument("SimTrajectory: no samples");
}

Pose SimTrajectory::at(double t) const {
  const double x = std::clamp((t - start()) * rate_hz_, 0.0, double(samples_.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), samples_.size() - 1);
  if (i + 1 >= samples_.size()) return samples_.back();
  const double f = x - double(i);
  const Pose& a = samples_[i];
  const Pose& b = samples_[i + 1];
  Pose p;
  p.t = t;
  p.position = (1 - f) * a.position + f * b.position;
  p.orientation = a.orientation.slerp(f, b.orientation);
  return p;
}

double SimTrajectory::length() const {
  double s = 0;
  for (std::size_t i = 1; i < samples_.size(); ++i)
    s += (samples_[i].position - samples_[i - 1].position).norm();
  return s;
}

namespace {

// The path's samples before smoothing and gait: position, heading (unwrapped), grade and the
// share of full speed (0 at rest).
struct Track {
  std::vector<double> x, y, z, yaw, grade, moving;

  void push(const Eigen::Vector3d& p, double heading, double g, double v) {
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
    yaw.push_back(heading);
    grade.push_back(g);
    moving.push_back(v);
  }
  Eigen::Vector3d last() const { return {x.back(), y.back(), z.back()}; }
  void hold(double seconds, double dt) {
    const int n = static_cast<int>(std::ceil(seconds / dt));
    for (int i = 0; i < n; ++i) push(last(), yaw.back(), grade.back(), 0.0);
  }
};

// Turn in place to the new heading, the short way round.
void turn_to(Track& tr, double heading, const MotionConfig& m, double dt) {
  const double d = std::remainder(heading - tr.yaw.back(), 2 * M_PI);
  const double last = tr.yaw.back();
  const int n = static_cast<int>(std::ceil((std::abs(d) / (m.turn_rate_dps * kDeg) + 0.5) / dt));
  for (int i = 1; i <= n; ++i) {
    const double f = double(i) / n, e = f * f * (3 - 2 * f);
    tr.push(tr.last(), last + d * e, tr.grade.back(), 0.0);
  }
}

// Along a leg on a trapezoidal speed profile, yaw kept continuous (unwrapped) for smoothing.
void drive_leg(Track& tr, const std::vector<Eigen::Vector3d>& leg, const MotionConfig& m,
               double dt) {
  const double len = path_length(leg);
  const double v = std::min(m.speed_mps, std::sqrt(m.accel_mps2 * len));
  const double t_acc = v / m.accel_mps2, d_acc = 0.5 * v * t_acc;
  const double t_cruise = (len - 2 * d_acc) / v;
  const double total = 2 * t_acc + t_cruise;
  const int n = static_cast<int>(std::ceil(total / dt));
  const double base_yaw = tr.yaw.back();
  for (int i = 1; i <= n; ++i) {
    const double t = std::min(total, i * dt);
    double s, speed;
    if (t < t_acc) {
      s = 0.5 * m.accel_mps2 * t * t;
      speed = m.accel_mps2 * t;
    } else if (t < t_acc + t_cruise) {
      s = d_acc + v * (t - t_acc);
      speed = v;
    } else {
      const double r = total - t;
      s = len - 0.5 * m.accel_mps2 * r * r;
      speed = m.accel_mps2 * r;
    }
    double g = 0;
    const double h = heading_at(leg, s, &g);
    tr.push(point_at(leg, s).position, base_yaw + std::remainder(h - base_yaw, 2 * M_PI), g,
            speed / m.speed_mps);
  }
  std::vector<double>& yaw = tr.yaw;
  for (std::size_t k = yaw.size() - n; k < yaw.size(); ++k)
    yaw[k] = yaw[k - 1] + std::remainder(yaw[k] - yaw[k - 1], 2 * M_PI);
}

// The smoothed track with the carrier's gait on it: sway, bob, look sweep, pitch with grade.
std::vector<Pose> gait_poses(const Track& tr, const MotionConfig& m, double start_time,
                             std::uint64_t seed) {
  const double dt = 1.0 / m.rate_hz;
  Random rng(stream_seed(seed, "motion"));
  const double ph[5] = {rng.uniform(0, 2 * M_PI), rng.uniform(0, 2 * M_PI),
                        rng.uniform(0, 2 * M_PI), rng.uniform(0, 2 * M_PI),
                        rng.uniform(0, 2 * M_PI)};
  std::vector<Pose> samples(tr.x.size());
  for (std::size_t i = 0; i < tr.x.size(); ++i) {
    const double t = i * dt;
    const double w = tr.moving[i];
    const double yaw = tr.yaw[i];
    const double step = 2 * M_PI * m.step_hz * t;
    const double ya = yaw + w * m.sway_yaw_deg * kDeg * std::sin(0.5 * step + ph[0]) +
                      m.look_sweep_deg * kDeg * std::sin(2 * M_PI * m.look_sweep_hz * t + ph[1]);
    const double pitch = -std::atan(tr.grade[i]) * m.pitch_follow - m.look_pitch_deg * kDeg +
                         w * 0.5 * kDeg * std::sin(step + ph[2]);
    const double roll = w * m.sway_roll_deg * kDeg * std::sin(0.5 * step + ph[3]);
    const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0);
    Pose& p = samples[i];
    p.t = start_time + t;
    p.position = Eigen::Vector3d(tr.x[i], tr.y[i], tr.z[i] + m.height_m) +
                 left * (w * m.sway_m * std::sin(0.5 * step + ph[4])) +
                 Eigen::Vector3d(0, 0, w * m.bob_m * std::sin(step + ph[2]));
    p.orientation = Eigen::AngleAxisd(ya, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    p.orientation.normalize();
  }
  return samples;
}

}  // namespace

SimTrajectory make_trajectory(const std::vector<std::vector<Eigen::Vector3d>>& legs,
                              const MotionConfig& m, double start_time, std::uint64_t seed) {
  if (legs.empty()) throw std::invalid_argument("make_trajectory: no legs");
  if (!(m.speed_mps > 0 && m.accel_mps2 > 0 && m.rate_hz > 0 && m.turn_rate_dps > 0))
    throw std::invalid_argument(
        "make_trajectory: speed, acceleration, rate and turn rate must be > 0");
  const double dt = 1.0 / m.rate_hz;
  Track tr;
  for (std::size_t li = 0; li < legs.size(); ++li) {
    if (legs[li].size() < 2 || path_length(legs[li]) < 0.2)
      throw std::invalid_argument("make_trajectory: leg " + std::to_string(li) +
                                  " is shorter than 0.2 m");
    const std::vector<Eigen::Vector3d> leg = round_corners(legs[li], m.corner_radius_m);
    double g0 = 0;
    const double h0 = heading_at(leg, 0.0, &g0);
    if (li == 0) {
      tr.push(leg.front(), h0, g0, 0.0);
      tr.hold(m.pause_s, dt);
    } else {
      turn_to(tr, h0, m, dt);
    }
    drive_leg(tr, leg, m, dt);
  }
  tr.hold(m.pause_s, dt);
  const double sigma = m.smoothing_s * m.rate_hz;
  for (std::vector<double>* v : {&tr.x, &tr.y, &tr.z, &tr.yaw, &tr.grade, &tr.moving})
    *v = gaussian_smooth(*v, sigma);
  return SimTrajectory(gait_poses(tr, m, start_time, seed), m.rate_hz);
}

}  // namespace adit::sim
