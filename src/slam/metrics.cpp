#include "adit/slam/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace adit::slam {

Eigen::Isometry3d interpolate(const Trajectory& truth, double t) {
  if (truth.empty()) throw std::invalid_argument("interpolate: empty trajectory");
  const auto& p = truth.poses;
  if (t <= p.front().t) return p.front().T;
  if (t >= p.back().t) return p.back().T;
  const auto it = std::upper_bound(p.begin(), p.end(), t,
                                   [](double x, const TimedPose3& q) { return x < q.t; });
  const TimedPose3& b = *it;
  const TimedPose3& a = *(it - 1);
  const double s = (t - a.t) / (b.t - a.t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = (1 - s) * a.T.translation() + s * b.T.translation();
  T.linear() = Eigen::Quaterniond(a.T.linear())
                   .slerp(s, Eigen::Quaterniond(b.T.linear()))
                   .toRotationMatrix();
  return T;
}

TrajectoryErrors trajectory_errors(const Trajectory& estimate, const Trajectory& truth,
                                   const std::vector<double>& lengths) {
  if (estimate.empty() || truth.empty())
    throw std::invalid_argument("trajectory_errors: empty trajectory");
  const std::size_t n = estimate.size();
  std::vector<Eigen::Isometry3d> gt(n), est(n);
  const Eigen::Isometry3d anchor =
      interpolate(truth, estimate.poses.front().t) * estimate.poses.front().T.inverse();
  std::vector<double> dist(n, 0.0);
  TrajectoryErrors e;
  double sq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    gt[i] = interpolate(truth, estimate.poses[i].t);
    est[i] = anchor * estimate.poses[i].T;
    if (i > 0) dist[i] = dist[i - 1] + (gt[i].translation() - gt[i - 1].translation()).norm();
    const double d = (gt[i].translation() - est[i].translation()).norm();
    sq += d * d;
    e.ate_max_m = std::max(e.ate_max_m, d);
  }
  e.ate_rmse_m = std::sqrt(sq / static_cast<double>(n));
  e.final_error_m = (gt.back().translation() - est.back().translation()).norm();
  e.length_m = dist.back();
  for (double L : lengths) {
    SegmentError s;
    s.length_m = L;
    double sum = 0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      j = std::max(j, i);
      while (j < n && dist[j] - dist[i] < L) ++j;
      if (j >= n) break;
      const Eigen::Isometry3d dg = gt[i].inverse() * gt[j];
      const Eigen::Isometry3d de = est[i].inverse() * est[j];
      const double err = (dg.inverse() * de).translation().norm() / (dist[j] - dist[i]) * 100.0;
      sum += err;
      s.max_percent = std::max(s.max_percent, err);
      ++s.segments;
    }
    s.mean_percent = s.segments > 0 ? sum / static_cast<double>(s.segments) : 0.0;
    e.segments.push_back(s);
  }
  return e;
}

}  // namespace adit::slam
