#include "adit/slam/keyframes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace adit::slam {

double lateral_extent(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> y;
  for (const auto& p : points)
    if (std::abs(p.x()) < 5.0) y.push_back(p.y());
  if (y.size() < 20) return 0.0;
  const auto at = [&](double q) {
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(y.size() - 1));
    std::nth_element(y.begin(), y.begin() + k, y.end());
    return y[static_cast<std::size_t>(k)];
  };
  const double lo = at(0.05);
  const double hi = at(0.95);
  return hi - lo;
}

KeyframeBuilder::KeyframeBuilder(const KeyframeConfig& config) : config_(config) {
  if (!(config.distance_m > 0) || !(config.rotation_rad > 0) || !(config.time_s > 0) ||
      !(config.voxel_m > 0.001) || !(config.min_distance_m > 0) ||
      !(config.max_distance_m >= config.min_distance_m) || !(config.max_range_m > 0))
    throw std::invalid_argument(
        "keyframes: distance, rotation, time, voxel (> 1 mm), min/max distance and range must "
        "be positive, max_distance >= min_distance");
  spacing_ = config.distance_m;
}

bool KeyframeBuilder::add(const Eigen::Isometry3d& T, double t,
                          const std::vector<Eigen::Vector3d>& points,
                          const Eigen::Isometry3d& T_points,
                          const std::vector<registration::PoseAxis>& weak_axes) {
  if (last_pose_) path_ += (T.translation() - last_pose_->translation()).norm();
  last_pose_ = T;
  ++frames_;
  bool start = keyframes_.empty();
  if (!start) {
    const Keyframe& k = keyframes_.back();
    const Eigen::Isometry3d d = k.T_odom_sensor.inverse() * T;
    const double angle = Eigen::AngleAxisd(d.rotation()).angle();
    start = d.translation().norm() >= spacing_ || angle >= config_.rotation_rad ||
            t - k.t >= config_.time_s;
  }
  if (start) {
    if (config_.adapt_to_width) {
      const double w = lateral_extent(points);
      if (w > 0)
        spacing_ =
            std::clamp(config_.width_factor * w, config_.min_distance_m, config_.max_distance_m);
    }
    Keyframe k;
    k.frame = frames_ - 1;
    k.t = t;
    k.T_odom_sensor = T;
    k.path_m = path_;
    k.spacing_m = spacing_;
    keyframes_.push_back(std::move(k));
    cells_.clear();
  }
  Keyframe& k = keyframes_.back();
  if (!weak_axes.empty()) k.degenerate = true;
  for (auto a : weak_axes)
    if (std::find(k.weak_axes.begin(), k.weak_axes.end(), a) == k.weak_axes.end())
      k.weak_axes.push_back(a);
  const Eigen::Isometry3d T_k_points = k.T_odom_sensor.inverse() * T_points;
  const double r2 = config_.max_range_m * config_.max_range_m;
  for (const auto& p : points) {
    if (p.squaredNorm() > r2) continue;
    const Eigen::Vector3d q = T_k_points * p;
    const Eigen::Vector3i c = (q / config_.voxel_m).array().floor().cast<int>();
    if (cells_.emplace(c, 0).second) k.points.push_back(q);
  }
  return start;
}

}  // namespace adit::slam
