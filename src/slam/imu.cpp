#include "adit/slam/imu.hpp"

#include <algorithm>

namespace adit::slam {
namespace {

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

// Calls visit(sample, from, to) for each piece of [t0, t1] over which one sample holds
// (each sample holds until the next one; outside the samples' span the nearest is held).
// `samples` sorted by time and not empty, t1 > t0.
template <class Visit>
void for_each_hold(const std::vector<ImuSample>& samples, double t0, double t1, Visit&& visit) {
  // First sample at or before t0 (or the first one).
  auto it = std::upper_bound(samples.begin(), samples.end(), t0,
                             [](double t, const ImuSample& s) { return t < s.t; });
  std::size_t i = it == samples.begin() ? 0 : static_cast<std::size_t>(it - samples.begin()) - 1;
  for (double t = t0; t < t1;) {
    const double next = i + 1 < samples.size() ? std::clamp(samples[i + 1].t, t, t1) : t1;
    visit(samples[i], t, next);
    if (next == t && i + 1 >= samples.size()) break;
    t = next;
    if (i + 1 < samples.size() && samples[i + 1].t <= t) ++i;
  }
}

}  // namespace

ImuIncrement integrate_imu(const std::vector<ImuSample>& samples, double t0, double t1,
                           const Eigen::Matrix3d& R0, const Eigen::Vector3d& gyro_bias) {
  ImuIncrement inc;
  inc.R1 = R0;
  if (samples.empty() || !(t1 > t0)) return inc;
  Eigen::Matrix3d R = R0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for_each_hold(samples, t0, t1, [&](const ImuSample& s, double from, double to) {
    const double dt = to - from;
    const Eigen::Vector3d a = R * s.accel;
    inc.dp += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    R = R * exp_so3((s.gyro - gyro_bias) * dt);
    if (s.t >= t0 && s.t <= t1) ++inc.samples;
  });
  inc.R1 = R;
  inc.dv = v;
  return inc;
}

RotationTrack integrate_rotation(const std::vector<ImuSample>& samples, double t0, double t1,
                                 const Eigen::Vector3d& gyro_bias) {
  RotationTrack track;
  if (samples.empty() || !(t1 > t0)) return track;
  Eigen::Quaterniond R = Eigen::Quaterniond::Identity();
  track.t.push_back(t0);
  track.R.push_back(R);
  for_each_hold(samples, t0, t1, [&](const ImuSample& s, double from, double to) {
    if (!(to > from)) return;
    R = (R * Eigen::Quaterniond(exp_so3((s.gyro - gyro_bias) * (to - from)))).normalized();
    track.t.push_back(to);
    track.R.push_back(R);
  });
  return track;
}

Eigen::Quaterniond RotationTrack::at(double time) const {
  if (t.empty()) return Eigen::Quaterniond::Identity();
  if (time <= t.front()) return R.front();
  if (time >= t.back()) return R.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
  const double s = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return R[k - 1].slerp(s, R[k]);
}

}  // namespace adit::slam
