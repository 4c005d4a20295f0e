#include "adit/slam/imu.hpp"

#include <algorithm>

namespace adit::slam {
namespace {

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

}  // namespace

ImuIncrement integrate_imu(const std::vector<ImuSample>& samples, double t0, double t1,
                           const Eigen::Matrix3d& R0, const Eigen::Vector3d& gyro_bias) {
  ImuIncrement inc;
  inc.R1 = R0;
  if (samples.empty() || !(t1 > t0)) return inc;
  // First sample at or before t0 (or the first one).
  auto it = std::upper_bound(samples.begin(), samples.end(), t0,
                             [](double t, const ImuSample& s) { return t < s.t; });
  std::size_t i = it == samples.begin() ? 0 : static_cast<std::size_t>(it - samples.begin()) - 1;
  double t = t0;
  Eigen::Matrix3d R = R0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  while (t < t1) {
    const double next = i + 1 < samples.size() ? std::min(samples[i + 1].t, t1) : t1;
    const double dt = std::max(0.0, next - t);
    const ImuSample& s = samples[i];
    const Eigen::Vector3d w = s.gyro - gyro_bias;
    const Eigen::Vector3d a = R * s.accel;
    inc.dp += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    R = R * exp_so3(w * dt);
    if (s.t >= t0 && s.t <= t1) ++inc.samples;
    t = next;
    if (i + 1 < samples.size() && samples[i + 1].t <= t) ++i;
    if (dt == 0.0 && i + 1 >= samples.size()) break;
  }
  // The loop above can stop early only when t reached t1.
  inc.R1 = R;
  inc.dv = v;
  return inc;
}

RotationTrack integrate_rotation(const std::vector<ImuSample>& samples, double t0, double t1,
                                 const Eigen::Vector3d& gyro_bias) {
  RotationTrack track;
  if (samples.empty() || !(t1 > t0)) return track;
  auto it = std::upper_bound(samples.begin(), samples.end(), t0,
                             [](double t, const ImuSample& s) { return t < s.t; });
  std::size_t i = it == samples.begin() ? 0 : static_cast<std::size_t>(it - samples.begin()) - 1;
  Eigen::Quaterniond R = Eigen::Quaterniond::Identity();
  track.t.push_back(t0);
  track.R.push_back(R);
  for (double t = t0; t < t1;) {
    const double next = i + 1 < samples.size() ? std::clamp(samples[i + 1].t, t, t1) : t1;
    if (next > t) {
      R = (R * Eigen::Quaterniond(exp_so3((samples[i].gyro - gyro_bias) * (next - t))))
              .normalized();
      track.t.push_back(next);
      track.R.push_back(R);
    }
    t = next;
    if (i + 1 < samples.size() && samples[i + 1].t <= t) ++i;
  }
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
