#pragma once
// Synthetic drifts for registration tests: a triangle mesh swept along a centreline
// (flat floor, vertical walls, arched roof), with niches, a side branch, floor boxes and a
// pipe, sampled into independent noisy "scans" with exact per-point normals (oriented
// toward the drift's interior). Header-only; deterministic for a given seed.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "adit/registration/types.hpp"

namespace adit::test {

struct Mesh {
  std::vector<Eigen::Vector3d> a, b, c, n;  // triangles and their unit normals
  void add(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
           const Eigen::Vector3d& ref, bool toward_ref) {
    Eigen::Vector3d nn = (p1 - p0).cross(p2 - p0);
    const double len = nn.norm();
    if (len < 1e-12) return;
    nn /= len;
    const Eigen::Vector3d centre = (p0 + p1 + p2) / 3.0;
    if ((nn.dot(ref - centre) > 0) != toward_ref) nn = -nn;
    a.push_back(p0), b.push_back(p1), c.push_back(p2), n.push_back(nn);
  }
  void quad(const Eigen::Vector3d& p00, const Eigen::Vector3d& p10, const Eigen::Vector3d& p11,
            const Eigen::Vector3d& p01, const Eigen::Vector3d& ref, bool toward_ref) {
    add(p00, p10, p11, ref, toward_ref);
    add(p00, p11, p01, ref, toward_ref);
  }
};

/// A centreline station: position of the floor centre, unit tangent and left direction.
struct Frame {
  Eigen::Vector3d pos, tangent, left;
};

/// Horseshoe profile in (lateral u, up v): floor, walls of `wall` m, circular arch of `rise` m.
inline std::vector<Eigen::Vector2d> horseshoe(double width, double wall, double rise) {
  std::vector<Eigen::Vector2d> p;
  const double h = width / 2;
  for (int i = 0; i <= 8; ++i) p.emplace_back(-h + width * i / 8.0, 0.0);  // floor
  for (int i = 1; i <= 6; ++i) p.emplace_back(h, wall * i / 6.0);          // left wall
  const double r = (h * h + rise * rise) / (2 * rise);                     // arch radius
  const double cv = wall + rise - r;
  const double a0 = std::atan2(wall - cv, h);
  const double a1 = std::numbers::pi - a0;
  for (int i = 1; i <= 14; ++i) {
    const double a = a0 + (a1 - a0) * i / 14.0;
    p.emplace_back(r * std::cos(a), cv + r * std::sin(a));
  }
  for (int i = 5; i >= 0; --i) p.emplace_back(-h, wall * i / 6.0);  // right wall
  return p;
}

struct Scan {
  registration::Points points;
  registration::Normals normals;
};

class SyntheticDrift {
 public:
  /// `curved`: the distinguishing drift (curve, ramp, niches, branch, boxes, pipe);
  /// otherwise a straight, level, featureless horseshoe drift of `length` m.
  explicit SyntheticDrift(bool curved, double length = 70.0) : curved_(curved), length_(length) {
    build();
  }

  Frame frame(double s) const {
    if (!curved_)
      return {Eigen::Vector3d(s, 0, 0), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
    // straight 15 m, then a 60 deg left curve of radius 35 m, then straight; 3% ramp.
    const double s0 = 15.0, R = 35.0, s1 = s0 + R * std::numbers::pi / 3;
    Eigen::Vector2d xy;
    double psi = 0;
    if (s < s0) {
      xy = {s, 0};
    } else if (s < s1) {
      psi = (s - s0) / R;
      xy = {s0 + R * std::sin(psi), R * (1 - std::cos(psi))};
    } else {
      psi = std::numbers::pi / 3;
      const Eigen::Vector2d e(s0 + R * std::sin(psi), R * (1 - std::cos(psi)));
      xy = e + (s - s1) * Eigen::Vector2d(std::cos(psi), std::sin(psi));
    }
    const double grade = 0.03;
    Frame f;
    f.pos = {xy.x(), xy.y(), grade * s};
    f.tangent = Eigen::Vector3d(std::cos(psi), std::sin(psi), grade).normalized();
    f.left = Eigen::Vector3d(-std::sin(psi), std::cos(psi), 0);
    return f;
  }

  /// Sensor position at station s (1.5 m above the floor centre).
  Eigen::Vector3d sensor(double s) const { return frame(s).pos + Eigen::Vector3d(0, 0, 1.5); }

  /// Samples every surface within `range` m of `sensor` at `density` points/m^2, each point
  /// with isotropic Gaussian noise of `noise` m per axis. World frame.
  Scan sample(const Eigen::Vector3d& sensor, double range, double density, double noise,
              std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::normal_distribution<double> N(0.0, noise);
    Scan scan;
    for (std::size_t i = 0; i < mesh_.a.size(); ++i) {
      const Eigen::Vector3d &A = mesh_.a[i], &B = mesh_.b[i], &C = mesh_.c[i];
      const Eigen::Vector3d centre = (A + B + C) / 3.0;
      if ((centre - sensor).norm() > range + 2.0) continue;
      const double area = 0.5 * (B - A).cross(C - A).norm();
      const int count = static_cast<int>(std::floor(area * density + U(rng)));
      for (int k = 0; k < count; ++k) {
        double u = U(rng), v = U(rng);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        Eigen::Vector3d p = A + u * (B - A) + v * (C - A);
        if ((p - sensor).norm() > range) continue;
        p += Eigen::Vector3d(N(rng), N(rng), N(rng));
        scan.points.push_back(p.cast<float>());
        scan.normals.push_back(mesh_.n[i].cast<float>());
      }
    }
    return scan;
  }

  const Mesh& mesh() const { return mesh_; }

 private:
  static constexpr double kWidth = 4.5, kWall = 3.0, kRise = 1.2;

  // Opening in the main drift's walls: niches on the left (u > 0), the branch on the right.
  bool opening(double s, const Eigen::Vector2d& uv) const {
    if (!curved_) return false;
    const bool left_wall = uv.x() > kWidth / 2 - 1e-6 && uv.y() > 1e-6 && uv.y() <= 2.5 + 1e-6;
    const bool right_wall = uv.x() < -kWidth / 2 + 1e-6 && uv.y() > 1e-6 && uv.y() <= kWall + 1e-6;
    for (double sn : kNiches)
      if (left_wall && std::abs(s - sn) < 1.0) return true;
    return right_wall && std::abs(s - kBranch) < 2.6;
  }

  void sweep(const std::vector<Eigen::Vector2d>& prof, double s_begin, double s_end, double ds,
             const Eigen::Vector2d& ref_uv, bool toward, bool cut) {
    const int steps = std::max(1, static_cast<int>(std::ceil((s_end - s_begin) / ds)));
    auto at = [&](double s, const Eigen::Vector2d& uv) {
      const Frame f = frame(s);
      return Eigen::Vector3d(f.pos + uv.x() * f.left + uv.y() * Eigen::Vector3d::UnitZ());
    };
    for (int j = 0; j < steps; ++j) {
      const double s0 = s_begin + (s_end - s_begin) * j / steps;
      const double s1 = s_begin + (s_end - s_begin) * (j + 1) / steps;
      const Eigen::Vector3d ref = at(0.5 * (s0 + s1), ref_uv);
      for (std::size_t k = 0; k + 1 < prof.size(); ++k) {
        const Eigen::Vector2d mid = 0.5 * (prof[k] + prof[k + 1]);
        if (cut && opening(0.5 * (s0 + s1), mid)) continue;
        mesh_.quad(at(s0, prof[k]), at(s1, prof[k]), at(s1, prof[k + 1]), at(s0, prof[k + 1]), ref,
                   toward);
      }
    }
  }

  // Axis-aligned box in a local frame (origin o, axes ex, ey, ez), extents [0,sx]x[0,sy]x[0,sz];
  // `inside` = normals face the box interior (a recess), else outward (an obstacle). No bottom.
  void box(const Eigen::Vector3d& o, const Eigen::Vector3d& ex, const Eigen::Vector3d& ey,
           const Eigen::Vector3d& ez, double sx, double sy, double sz, bool inside,
           bool skip_min_y_face) {
    auto P = [&](double x, double y, double z) {
      return Eigen::Vector3d(o + x * ex + y * ey + z * ez);
    };
    const Eigen::Vector3d centre = P(sx / 2, sy / 2, sz / 2);
    const int n = 4;
    auto face = [&](auto&& f) {
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          mesh_.quad(f(i / double(n), j / double(n)), f((i + 1) / double(n), j / double(n)),
                     f((i + 1) / double(n), (j + 1) / double(n)),
                     f(i / double(n), (j + 1) / double(n)), centre, inside);
    };
    face([&](double a, double b) { return P(a * sx, b * sy, sz); });  // top
    face([&](double a, double b) { return P(0, a * sy, b * sz); });   // x min
    face([&](double a, double b) { return P(sx, a * sy, b * sz); });  // x max
    if (!skip_min_y_face) face([&](double a, double b) { return P(a * sx, 0, b * sz); });
    face([&](double a, double b) { return P(a * sx, sy, b * sz); });             // y max
    if (inside) face([&](double a, double b) { return P(a * sx, b * sy, 0); });  // recess floor
  }

  void build() {
    const auto prof = horseshoe(kWidth, kWall, kRise);
    sweep(prof, 0.0, length_, 0.5, Eigen::Vector2d(0, 2.0), true, true);
    if (!curved_) return;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    // Niches: 2 m wide, 1.5 m deep (two), 2.5 m tall recesses in the left wall.
    for (int i = 0; i < 2; ++i) {
      const Frame f = frame(kNiches[i]);
      const double depth = i == 0 ? 1.5 : 1.0;
      box(f.pos + (kWidth / 2) * f.left - 1.0 * f.tangent, f.tangent, f.left, up, 2.0, depth, 2.5,
          true, true);
    }
    // Side branch: 4 m wide, leaving to the right at 55 deg, 16 m long.
    {
      const Frame f = frame(kBranch);
      const double ang = -55.0 * std::numbers::pi / 180.0;
      const Eigen::Vector3d t2 = Eigen::AngleAxisd(ang, up) *
                                 Eigen::Vector3d(f.tangent.x(), f.tangent.y(), 0).normalized();
      const Eigen::Vector3d l2 = up.cross(t2);
      const Eigen::Vector3d o = f.pos + (kWidth / 2) * (-f.left);
      const auto bprof = horseshoe(4.0, kWall, 1.0);
      const int steps = 32;
      for (int j = 0; j < steps; ++j) {
        const double s0 = 16.0 * j / steps, s1 = 16.0 * (j + 1) / steps;
        auto at = [&](double s, const Eigen::Vector2d& uv) {
          return Eigen::Vector3d(o + s * t2 + uv.x() * l2 + uv.y() * up);
        };
        const Eigen::Vector3d ref = at(0.5 * (s0 + s1), {0, 2});
        for (std::size_t k = 0; k + 1 < bprof.size(); ++k)
          mesh_.quad(at(s0, bprof[k]), at(s1, bprof[k]), at(s1, bprof[k + 1]), at(s0, bprof[k + 1]),
                     ref, true);
      }
    }
    // Floor boxes (equipment), outward normals.
    {
      const Frame f = frame(8.0);
      box(f.pos - 1.8 * f.left, f.tangent, f.left, up, 2.0, 1.0, 1.4, false, false);
      const Frame g = frame(47.0);
      const Eigen::Vector3d ex = Eigen::AngleAxisd(0.4, up) * g.tangent;
      box(g.pos + 0.6 * g.left, ex, up.cross(ex).normalized(), up, 1.2, 0.8, 0.9, false, false);
      const Frame h = frame(31.0);
      box(h.pos - 2.0 * h.left, h.tangent, h.left, up, 3.0, 0.7, 0.6, false, false);
    }
    // A pipe (radius 0.2 m) along the upper left wall from s = 4 to 40 m, outward normals.
    {
      std::vector<Eigen::Vector2d> circle;
      const Eigen::Vector2d c(kWidth / 2 - 0.35, 2.7);
      for (int i = 0; i <= 12; ++i) {
        const double a = 2 * std::numbers::pi * i / 12.0;
        circle.push_back(c + 0.2 * Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
      sweep(circle, 4.0, 40.0, 0.5, c, false, false);
    }
  }

  static constexpr double kNiches[2] = {22.0, 40.0};
  static constexpr double kBranch = 55.0;
  bool curved_;
  double length_;
  Mesh mesh_;
};

/// Applies T to points (and rotates normals).
inline Scan transform(const Scan& in, const Eigen::Isometry3d& T) {
  Scan out;
  out.points.reserve(in.points.size());
  out.normals.reserve(in.normals.size());
  for (const auto& p : in.points) out.points.push_back((T * p.cast<double>()).cast<float>());
  for (const auto& n : in.normals)
    out.normals.push_back((T.linear() * n.cast<double>()).cast<float>());
  return out;
}

/// Random 6-DoF transform: any yaw, roll and pitch up to `max_tilt_deg`, translation of
/// uniformly random direction and length up to `max_translation` m.
inline Eigen::Isometry3d random_transform(std::mt19937_64& rng, double max_tilt_deg,
                                          double max_translation) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double tilt = max_tilt_deg * std::numbers::pi / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(std::numbers::pi * U(rng), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(tilt * U(rng), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(tilt * U(rng), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  Eigen::Vector3d d(U(rng), U(rng), U(rng));
  while (d.norm() < 1e-3 || d.norm() > 1.0) d = {U(rng), U(rng), U(rng)};
  T.translation() = d.normalized() * max_translation * 0.5 * (U(rng) + 1.0);
  return T;
}

/// Translation (m) and rotation (deg) between two transforms.
inline std::pair<double, double> pose_error(const Eigen::Isometry3d& a,
                                            const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return {d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle() * 180.0 / std::numbers::pi};
}

}  // namespace adit::test
