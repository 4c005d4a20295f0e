#include "adit/sim/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "adit/sim/layout.hpp"

namespace adit::sim {

MovingObject::Placement MovingObject::at(double t) const {
  const double len = path_length(path);
  Placement p{path.front(), Eigen::Vector3d::UnitX()};
  if (len <= 0) return p;
  double s = std::fmod(std::max(0.0, (t + phase_s) * speed_mps), 2 * len);
  const bool back = s > len;
  if (back) s = 2 * len - s;
  const PathPoint pp = point_at(path, s);
  p.floor = pp.position;
  Eigen::Vector3d h(pp.tangent.x(), pp.tangent.y(), 0);
  if (h.norm() > 1e-9) p.heading = h.normalized() * (back ? -1.0 : 1.0);
  return p;
}

bool ray_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                double r, double& t0, double& t1) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r;
  const double disc = b * b - cc;
  if (disc <= 0) return false;
  const double s = std::sqrt(disc);
  t0 = -b - s;
  t1 = -b + s;
  return t1 > 0;
}

namespace {
// Ray against an axis-aligned box [lo, hi] in the object's frame.
double slab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
            const Eigen::Vector3d& hi) {
  double tmin = 0, tmax = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    tmin = std::max(tmin, a);
    tmax = std::min(tmax, b);
    if (tmin > tmax) return std::numeric_limits<double>::infinity();
  }
  return tmin > 0 ? tmin : std::numeric_limits<double>::infinity();
}

struct Local {
  Eigen::Vector3d o, d;
};
Local to_local(const MovingObject::Placement& pl, const Eigen::Vector3d& o,
               const Eigen::Vector3d& d) {
  const Eigen::Vector3d x = pl.heading, y(-x.y(), x.x(), 0);
  const Eigen::Vector3d r = o - pl.floor;
  return {{r.dot(x), r.dot(y), r.z()}, {d.dot(x), d.dot(y), d.z()}};
}
}  // namespace

double MovingObject::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                               double t) const {
  const double inf = std::numeric_limits<double>::infinity();
  const Placement pl = at(t);
  const Local l = to_local(pl, origin, dir);
  if (shape == Shape::vehicle)
    return slab(l.o, l.d, {-0.5 * length_m, -0.5 * width_m, 0.3},
                {0.5 * length_m, 0.5 * width_m, vehicle_height_m});
  // Vertical cylinder with flat top.
  double best = inf;
  const double a = l.d.x() * l.d.x() + l.d.y() * l.d.y();
  if (a > 1e-12) {
    const double b = l.o.x() * l.d.x() + l.o.y() * l.d.y();
    const double c = l.o.x() * l.o.x() + l.o.y() * l.o.y() - radius_m * radius_m;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double s = (-b - std::sqrt(disc)) / a;
      const double zc = l.o.z() + s * l.d.z();
      if (s > 0 && zc >= 0 && zc <= height_m) best = s;
    }
  }
  if (std::abs(l.d.z()) > 1e-12) {
    const double s = (height_m - l.o.z()) / l.d.z();
    const Eigen::Vector3d q = l.o + s * l.d;
    if (s > 0 && q.x() * q.x() + q.y() * q.y() <= radius_m * radius_m) best = std::min(best, s);
  }
  return best;
}

double MovingObject::surface_distance(const Eigen::Vector3d& p, double t) const {
  const Placement pl = at(t);
  const Local l = to_local(pl, p, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d q = l.o;
  if (shape == Shape::vehicle) {
    const Eigen::Vector3d lo(-0.5 * length_m, -0.5 * width_m, 0.3),
        hi(0.5 * length_m, 0.5 * width_m, vehicle_height_m);
    const Eigen::Vector3d c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
    const Eigen::Vector3d d = (q - c).cwiseAbs() - h;
    const double outside = d.cwiseMax(0.0).norm();
    return outside > 0 ? outside : -d.maxCoeff();
  }
  const double rho = std::hypot(q.x(), q.y());
  const double dr = rho - radius_m, dz = std::max(q.z() - height_m, -q.z());
  if (dr > 0 || dz > 0) return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
  return std::min(-dr, -dz);
}

}  // namespace adit::sim
