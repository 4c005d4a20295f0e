#include "adit/slam/deskew.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "adit/registration/skew.hpp"

namespace adit::slam {

using registration::skew;

Eigen::Isometry3d twist_exp(const Twist& twist, double dt) {
  const Eigen::Vector3d w = twist.angular * dt;
  const Eigen::Vector3d u = twist.linear * dt;
  const double a = w.norm();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d W = skew(w);
  if (a < 1e-9) {
    T.linear() = Eigen::Matrix3d::Identity() + W;
    T.translation() = u + 0.5 * W * u;
    return T;
  }
  T.linear() = Eigen::AngleAxisd(a, w / a).toRotationMatrix();
  const Eigen::Matrix3d V = Eigen::Matrix3d::Identity() + (1 - std::cos(a)) / (a * a) * W +
                            (a - std::sin(a)) / (a * a * a) * W * W;
  T.translation() = V * u;
  return T;
}

Twist twist_between(const Eigen::Isometry3d& T_a, const Eigen::Isometry3d& T_b, double dt) {
  Twist tw;
  if (!(dt > 0)) return tw;
  const Eigen::Isometry3d D = T_a.inverse() * T_b;
  const Eigen::AngleAxisd aa(D.linear());
  const double a = aa.angle();
  const Eigen::Vector3d w = aa.axis() * a;
  const Eigen::Matrix3d W = skew(w);
  Eigen::Matrix3d Vinv = Eigen::Matrix3d::Identity() - 0.5 * W;
  if (a > 1e-9) Vinv += (1.0 / (a * a)) * (1 - (a * std::sin(a)) / (2 * (1 - std::cos(a)))) * W * W;
  tw.angular = w / dt;
  tw.linear = Vinv * D.translation() / dt;
  return tw;
}

std::vector<Eigen::Vector3d> deskew(const std::vector<Eigen::Vector3d>& points,
                                    const std::vector<double>& times, double t_ref,
                                    const Twist& twist) {
  if (points.size() != times.size())
    throw std::invalid_argument("deskew: " + std::to_string(points.size()) + " points but " +
                                std::to_string(times.size()) + " times");
  std::vector<Eigen::Vector3d> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = twist_exp(twist, times[i] - t_ref) * points[i];
  return out;
}

std::vector<Eigen::Vector3d> deskew(const std::vector<Eigen::Vector3d>& points,
                                    const std::vector<double>& times, double t_ref,
                                    const RotationTrack& track, const Eigen::Vector3d& linear) {
  if (points.size() != times.size())
    throw std::invalid_argument("deskew: " + std::to_string(points.size()) + " points but " +
                                std::to_string(times.size()) + " times");
  if (track.t.empty()) throw std::invalid_argument("deskew: empty rotation track");
  const Eigen::Quaterniond ref_inv = track.at(t_ref).conjugate();
  std::vector<Eigen::Vector3d> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = (ref_inv * track.at(times[i])) * points[i] + (times[i] - t_ref) * linear;
  return out;
}

}  // namespace adit::slam
