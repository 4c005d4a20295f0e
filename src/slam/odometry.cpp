#include "adit/slam/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "adit/registration/downsample.hpp"
#include "adit/slam/deskew.hpp"

namespace adit::slam {
namespace {

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

std::vector<Eigen::Vector3d> voxelize(const std::vector<Eigen::Vector3d>& pts, double voxel) {
  registration::Points f(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) f[i] = pts[i].cast<float>();
  registration::DownsampleConfig dc;
  dc.voxel_size = static_cast<float>(voxel);
  dc.isolated.enabled = false;
  const auto r = registration::downsample(f, dc);
  std::vector<Eigen::Vector3d> out;
  out.reserve(r.indices.size());
  for (int i : r.indices) out.push_back(pts[static_cast<std::size_t>(i)]);
  return out;
}

void validate(const OdometryConfig& c) {
  if (!(c.min_range >= 0 && c.max_range > c.min_range))
    throw std::invalid_argument("Odometry: need 0 <= min_range < max_range");
  if (!(c.map_voxel_ratio > 0 && c.source_voxel_ratio > 0))
    throw std::invalid_argument("Odometry: voxel ratios must be positive");
  if (!(c.initial_threshold > 0 && c.min_threshold > 0 && c.min_threshold <= c.initial_threshold))
    throw std::invalid_argument("Odometry: need 0 < min_threshold <= initial_threshold");
  if (!(c.measurement_inflation > 0 && c.weak_variance > 0 && c.threshold_range > 0 &&
        c.min_motion >= 0))
    throw std::invalid_argument(
        "Odometry: measurement_inflation, weak_variance, threshold_range must be > 0, min_motion "
        ">= 0");
  if (!(c.angular_rate_gain > 0 && c.angular_rate_gain <= 1))
    throw std::invalid_argument("Odometry: angular_rate_gain must be in (0, 1]");
  if (!(c.gyro_bias_gain >= 0 && c.gyro_bias_gain < 1))
    throw std::invalid_argument("Odometry: gyro_bias_gain must be in [0, 1)");
  if (!(c.held_velocity_sigma >= 0 && c.manoeuvre_speed_change > 0 && c.manoeuvre_window > 0))
    throw std::invalid_argument(
        "Odometry: need held_velocity_sigma >= 0, manoeuvre_speed_change > 0, manoeuvre_window > "
        "0");
}

}  // namespace

Odometry::Odometry(const OdometryConfig& config, std::vector<ImuSample> imu)
    : config_(config), imu_(std::move(imu)), map_(config.map) {
  validate(config_);
  for (std::size_t i = 1; i < imu_.size(); ++i)
    if (imu_[i].t < imu_[i - 1].t)
      throw std::invalid_argument("Odometry: IMU sample " + std::to_string(i) +
                                  " goes back in time");
}

double Odometry::motion_metric(const Eigen::Isometry3d& D) const {
  const double rot = Eigen::AngleAxisd(D.linear()).angle();
  return D.translation().norm() + 2.0 * config_.threshold_range * std::sin(0.5 * rot);
}

double Odometry::threshold() const {
  if (deviation_count_ == 0) return config_.initial_threshold;
  const double sigma = std::sqrt(deviation_sq_sum_ / deviation_count_);
  return std::clamp(3.0 * sigma, config_.min_threshold, config_.initial_threshold);
}

namespace {

// The frame's points within range, and their times on the frame's clock (a frame whose point
// times are relative to its start is moved to t).
std::vector<Eigen::Vector3d> ranged_points(const PointCloud& frame, double t,
                                           const OdometryConfig& c, std::vector<double>& times) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(frame.size());
  double offset = 0;
  if (frame.has_time()) {
    std::vector<double> tt(frame.time);
    std::nth_element(tt.begin(), tt.begin() + static_cast<long>(tt.size() / 2), tt.end());
    const double median = tt.empty() ? t : tt[tt.size() / 2];
    offset = std::abs(median - t) < 1.0 ? 0.0 : t;
  }
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const Eigen::Vector3d p = frame.absolute(i);
    const double r = p.norm();
    if (!p.allFinite() || r < c.min_range || r > c.max_range) continue;
    pts.push_back(p);
    if (frame.has_time()) times.push_back(frame.time[i] + offset);
  }
  return pts;
}

}  // namespace

const OdometryFrame& Odometry::process(const PointCloud& frame, double t) {
  if (!frames_.empty() && !(t > frames_.back().t))
    throw std::invalid_argument("Odometry: frame time " + std::to_string(t) + " does not increase");
  check_consistent(frame);
  std::vector<double> times;
  std::vector<Eigen::Vector3d> pts = ranged_points(frame, t, config_, times);
  OdometryFrame out;
  out.t = t;
  const bool first = frames_.empty();
  const double dt = first ? 0.0 : t - frames_.back().t;
  if (!first) frame_period_ = dt;
  const Eigen::Isometry3d T_prev =
      first ? Eigen::Isometry3d::Identity() : frames_.back().T_odom_sensor;
  const Eigen::Isometry3d T_pred = predict(t, dt, T_prev);
  const Eigen::Isometry3d mid_from_stamp = deskew_sweep(pts, times, t, T_pred.linear(), out);
  last_points_ = pts;
  const double v = map_.config().voxel_size;
  std::vector<Eigen::Vector3d> map_pts = voxelize(pts, config_.map_voxel_ratio * v);
  const std::vector<Eigen::Vector3d> src = voxelize(map_pts, config_.source_voxel_ratio * v);
  out.points = src.size();
  Eigen::Isometry3d T = T_pred;
  if (!first && !map_.empty() && src.size() >= 6)
    T = register_to_map(src, T_prev, T_pred, mid_from_stamp, t, dt, out);
  out.T_odom_sensor = T;
  // The map takes the frame's points at their pose.
  points_pose_ = T * mid_from_stamp;
  for (auto& p : map_pts) p = points_pose_ * p;
  map_.add(map_pts, points_pose_.translation());
  frames_.push_back(out);
  return frames_.back();
}

Eigen::Isometry3d Odometry::predict(double t, double dt, const Eigen::Isometry3d& T_prev) {
  Eigen::Matrix3d R_pred = T_prev.linear();
  if (frames_.empty()) {
    Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
    if (has_imu()) {
      // Gravity as the mean specific force over the first 0.2 s (the filter refines it).
      Eigen::Vector3d f = Eigen::Vector3d::Zero();
      int n = 0;
      for (const auto& s : imu_)
        if (s.t >= t - 0.05 && s.t <= t + 0.2) f += s.accel, ++n;
      if (n == 0) f = imu_.front().accel, n = 1;
      c0 = -f / n;
    }
    filter_.emplace(config_.motion, has_imu(), Eigen::Vector3d::Zero(), c0);
  } else if (has_imu()) {
    const ImuIncrement inc = integrate_imu(imu_, frames_.back().t, t, T_prev.linear(), gyro_bias_);
    R_pred = inc.R1;
    filter_->predict(dt, inc.dp, inc.dv);
  } else {
    R_pred = T_prev.linear() * exp_so3(angular_rate_ * dt);
    filter_->predict(dt, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  Eigen::Isometry3d T_pred = Eigen::Isometry3d::Identity();
  T_pred.linear() = R_pred;
  T_pred.translation() = filter_->position();
  return T_pred;
}

// Deskews to the middle of the sweep with the predicted twist (about the middle, an error in
// the twist bends the frame symmetrically instead of turning it, so it does not feed back into
// the next twist estimate). Returns the pose at the points' time relative to the stamp's.
Eigen::Isometry3d Odometry::deskew_sweep(std::vector<Eigen::Vector3d>& pts,
                                         const std::vector<double>& times, double t,
                                         const Eigen::Matrix3d& R_pred, OdometryFrame& out) const {
  Twist tw;
  tw.angular = angular_rate_;
  tw.linear = R_pred.transpose() * filter_->velocity();
  double t_mid = t;
  std::optional<Eigen::Matrix3d> R_stamp_mid;  // from the gyro track, when there is one
  if (config_.deskew && !times.empty()) {
    const auto [lo, hi] = std::minmax_element(times.begin(), times.end());
    t_mid = 0.5 * (*lo + *hi);
    if (has_imu()) {
      // The gyro's own track over the sweep: it follows vibration a constant twist cannot.
      const RotationTrack track =
          integrate_rotation(imu_, *lo, std::max(*hi, *lo + 1e-3), gyro_bias_);
      tw.angular = log_so3(track.R.back().toRotationMatrix()) / (track.t.back() - track.t.front());
      pts = deskew(pts, times, t_mid, track, tw.linear);
      R_stamp_mid = (track.at(t).conjugate() * track.at(t_mid)).toRotationMatrix();
    } else {
      pts = deskew(pts, times, t_mid, tw);
    }
    out.deskewed = true;
  }
  // The gyro track also turns the pose at the points' time into the stamp's: under
  // vibration the mean rate of the sweep misses the turn to its middle by tenths of a degree.
  Eigen::Isometry3d mid_from_stamp = twist_exp(tw, t_mid - t);
  if (R_stamp_mid) mid_from_stamp.linear() = *R_stamp_mid;
  return mid_from_stamp;
}

// Registers the frame's points to the local map from the prediction, updates the motion
// filter, the adaptive threshold, the gyro bias and the angular rate; returns the pose.
Eigen::Isometry3d Odometry::register_to_map(const std::vector<Eigen::Vector3d>& src,
                                            const Eigen::Isometry3d& T_prev,
                                            const Eigen::Isometry3d& T_pred,
                                            const Eigen::Isometry3d& mid_from_stamp, double t,
                                            double dt, OdometryFrame& out) {
  Eigen::Isometry3d T = T_pred;
  out.threshold = threshold();
  const FrameRegistration reg =
      register_frame(src, map_, T_pred * mid_from_stamp, out.threshold, config_.registration);
  const Eigen::Isometry3d T_reg = reg.T_odom_sensor * mid_from_stamp.inverse();
  out.iterations = reg.iterations;
  out.inliers = reg.inliers;
  out.rmse = reg.rmse;
  out.degenerate = !reg.held.empty();
  out.min_eigenvalue = reg.information_at_prediction.eigenvalues(0);
  for (int i : reg.held) out.weak_axes.push_back(reg.information_at_prediction.dominant_axis(i));
  if (reg.inliers >= 6) {
    const double sigma = std::max(reg.rmse, 0.01);
    const Eigen::Matrix3d cov =
        config_.measurement_inflation * translation_covariance(reg.information_at_prediction, sigma,
                                                               reg.held, config_.weak_variance);
    const auto held = weak_translations(reg.information_at_prediction, reg.held);
    filter_->update(T_reg.translation(), cov, held);
    hold_steady_velocity(t, held);
    T.linear() = T_reg.linear();
    T.translation() = filter_->position();
  }
  // Adaptive threshold: how far the prediction was from the result, counted only for
  // frames that moved (at rest every deviation is ~0 and the threshold would collapse to
  // its floor just before the carrier sets off, so the first metres lag out of reach).
  if (motion_metric(T_prev.inverse() * T) > config_.min_motion) {
    const double dev = motion_metric(T_pred.inverse() * T);
    deviation_sq_sum_ += dev * dev;
    ++deviation_count_;
  }
  const Eigen::Matrix3d& R_pred = T_pred.linear();
  const Eigen::Vector3d drot = log_so3(R_pred.transpose() * T.linear());
  if (has_imu() && !out.degenerate && dt > 0) gyro_bias_ -= config_.gyro_bias_gain * drot / dt;
  if (dt > 0) {
    const double a = config_.angular_rate_gain;
    angular_rate_ =
        (1 - a) * angular_rate_ + a * log_so3(T_prev.linear().transpose() * T.linear()) / dt;
  }
  return T;
}

void Odometry::hold_steady_velocity(double t, const std::vector<Eigen::Vector3d>& held) {
  const Eigen::Vector3d v = filter_->velocity();
  recent_velocity_.emplace_back(t, v);
  while (recent_velocity_.front().first < t - config_.manoeuvre_window)
    recent_velocity_.pop_front();
  const bool manoeuvre =
      (v - recent_velocity_.front().second).norm() > config_.manoeuvre_speed_change;
  if (held.empty() || manoeuvre) steady_velocity_ = v;
  if (!held.empty() && has_imu() && config_.held_velocity_sigma > 0)
    filter_->hold_velocity(held, steady_velocity_, config_.held_velocity_sigma);
}

double path_length(const std::vector<OdometryFrame>& frames) {
  double d = 0;
  for (std::size_t i = 1; i < frames.size(); ++i)
    d += (frames[i].T_odom_sensor.translation() - frames[i - 1].T_odom_sensor.translation()).norm();
  return d;
}

std::vector<DegenerateStretch> degenerate_stretches(const std::vector<OdometryFrame>& frames,
                                                    std::size_t min_frames, std::size_t max_gap) {
  std::vector<DegenerateStretch> out;
  std::size_t i = 0;
  while (i < frames.size()) {
    if (!frames[i].degenerate) {
      ++i;
      continue;
    }
    std::size_t last = i, j = i + 1, count = 1;
    while (j < frames.size() && j - last <= max_gap + 1) {
      if (frames[j].degenerate) last = j, ++count;
      ++j;
    }
    if (count >= min_frames) {
      DegenerateStretch s;
      s.first_frame = i;
      s.last_frame = last;
      s.t0 = frames[i].t;
      s.t1 = frames[last].t;
      for (std::size_t k = i; k <= last; ++k) {
        if (k > i)
          s.length_m +=
              (frames[k].T_odom_sensor.translation() - frames[k - 1].T_odom_sensor.translation())
                  .norm();
        for (auto a : frames[k].weak_axes)
          if (std::find(s.axes.begin(), s.axes.end(), a) == s.axes.end()) s.axes.push_back(a);
      }
      out.push_back(s);
    }
    i = last + 1;
  }
  return out;
}

}  // namespace adit::slam
