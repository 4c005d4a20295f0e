#include "adit/sim/mine_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "adit/sim/random.hpp"
#include "noise.hpp"

namespace adit::sim {
namespace {

enum class Part : std::uint8_t { floor, wall, cap, infra };

struct ProfileVertex {
  double u, v;    // lateral (left positive), height above floor centre
  double nu, nv;  // outward normal in the section plane
  bool floor;
};

// The closed nominal section, counter-clockwise seen along the drift: floor left to
// right, right wall up, arch over, left wall down.
std::vector<ProfileVertex> make_profile(const DriftProfile& p, double res) {
  std::vector<ProfileVertex> out;
  const double half = 0.5 * p.width_m, rise = p.height_m - p.wall_height_m;
  const int nf = std::max(2, static_cast<int>(std::ceil(p.width_m / res)));
  const int nw = std::max(1, static_cast<int>(std::ceil(p.wall_height_m / res)));
  const double arc = M_PI * 0.5 * (half + rise);  // approximate ellipse half-perimeter
  const int na = std::max(4, static_cast<int>(std::ceil(arc / res)));
  const double r2 = std::sqrt(0.5);
  // Floor from left (+half) to right (-half); the corners carry averaged normals.
  for (int j = 0; j <= nf; ++j) {
    const double u = half - p.width_m * j / nf;
    double nu = 0, nv = -1;
    if (j == 0) nu = r2, nv = -r2;
    if (j == nf) nu = -r2, nv = -r2;
    out.push_back({u, 0.0, nu, nv, true});
  }
  for (int j = 1; j <= nw; ++j) out.push_back({-half, p.wall_height_m * j / nw, -1, 0, false});
  for (int j = 1; j < na; ++j) {
    const double th = M_PI * j / na;  // 0 at the right springline, pi at the left
    const double u = -half * std::cos(th), v = p.wall_height_m + rise * std::sin(th);
    Eigen::Vector2d n(-std::cos(th) / half, std::sin(th) / std::max(rise, 1e-3));
    n.normalize();
    out.push_back({u, v, n.x(), n.y(), false});
  }
  for (int j = 0; j < nw; ++j) out.push_back({half, p.wall_height_m * (nw - j) / nw, 1, 0, false});
  return out;
}

struct Cavity {
  double s;
  Eigen::Vector3d centre;
  double depth, radius;
};

struct Frame {
  Eigen::Vector3d p, t, l;  // floor centre, tangent, left (horizontal)
};

Frame frame_at(const Drift& d, double s, double res) {
  const double len = d.length();
  const Eigen::Vector3d a = point_at(d.centerline, std::max(0.0, s - 2 * res)).position;
  const Eigen::Vector3d b = point_at(d.centerline, std::min(len, s + 2 * res)).position;
  Eigen::Vector3d h = b - a;
  h.z() = 0;
  if (h.norm() < 1e-9) h = Eigen::Vector3d::UnitX();
  h.normalize();
  Frame f;
  f.p = point_at(d.centerline, s).position;
  f.t = (b - a).normalized();
  f.l = Eigen::Vector3d(-h.y(), h.x(), 0);
  return f;
}

class DriftSurface {
 public:
  DriftSurface(const Drift& d, const ReliefConfig& relief, std::uint64_t seed, int index)
      : d_(d),
        relief_(relief),
        seed_(d.relief_seed ? d.relief_seed : stream_seed(seed, "relief", index)) {
    Random rng(stream_seed(seed_, "cavities"));
    const double len = d.length();
    const int n = static_cast<int>(std::round(len * d.overbreak_per_100m / 100.0));
    for (int k = 0; k < n; ++k) {
      const double s = rng.uniform(0, len);
      const Frame f = frame_at(d, s, 0.25);
      const double th = rng.uniform(0.0, M_PI);  // on the walls or the arch
      const double half = 0.5 * d.profile.width_m;
      const double u = -half * std::cos(th);
      const double v =
          std::min(d.profile.roof_at(u), 1.0 + (d.profile.height_m - 1.0) * std::sin(th));
      Cavity c;
      c.s = s;
      c.centre = f.p + u * f.l + v * Eigen::Vector3d::UnitZ();
      c.depth =
          rng.uniform(relief.overbreak_depth_m[0], relief.overbreak_depth_m[1]) * d.relief_scale;
      c.radius = rng.uniform(relief.overbreak_radius_m[0], relief.overbreak_radius_m[1]);
      cavities_.push_back(c);
    }
  }

  // Displacement along the outward normal at nominal point `p` (station arc length s).
  double displacement(const Eigen::Vector3d& p, double s, double v, bool floor) const {
    const Eigen::Vector3d q = p - d_.relief_shift;
    double disp = 0;
    for (int o = 0; o < 4; ++o)
      disp += relief_.amplitudes_m[o] * detail::value_noise(q / relief_.wavelengths_m[o],
                                                            seed_ + static_cast<std::uint64_t>(o));
    disp *= d_.relief_scale;
    if (floor) return disp * relief_.floor_factor;
    if (v > d_.profile.wall_height_m) disp *= d_.roof_relief_scale;
    for (const Cavity& c : cavities_) {
      if (std::abs(c.s - s) > 3 * c.radius) continue;
      disp += c.depth *
              std::exp(-(q - c.centre + d_.relief_shift).squaredNorm() / (c.radius * c.radius));
    }
    return disp;
  }

  // Floor-only vertical offsets (ruts, sump), positive down.
  double floor_drop(double u, double s) const {
    double drop = 0;
    if (d_.profile.rut_depth_m > 0)
      drop += d_.profile.rut_depth_m * std::exp(-std::pow((std::abs(u) - 1.1) / 0.3, 2));
    if (d_.sump_depth_m > 0) {
      const double x = std::clamp((s - (d_.length() - d_.sump_length_m)) / 1.5, 0.0, 1.0);
      drop += d_.sump_depth_m * x * x * (3 - 2 * x);
    }
    return drop;
  }

  Eigen::Vector3d surface(const Frame& f, const ProfileVertex& pv, double s) const {
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d nominal = f.p + pv.u * f.l + pv.v * up;
    const Eigen::Vector3d n = pv.nu * f.l + pv.nv * up;
    Eigen::Vector3d out = nominal + n * displacement(nominal, s, pv.v, pv.floor);
    if (pv.floor) out.z() -= floor_drop(pv.u, s);
    return out;
  }

  double face_displacement(const Eigen::Vector3d& p) const {
    return 0.5 * (displacement(p, -1e9, 0, false) + 0.15);
  }

 private:
  const Drift& d_;
  const ReliefConfig& relief_;
  std::uint64_t seed_;
  std::vector<Cavity> cavities_;
};

void add_cap(TriangleMesh& mesh, const std::vector<int>& ring, const DriftSurface& surf,
             const Frame& f, const std::vector<ProfileVertex>& profile, double outward_sign,
             double height, double res, PointLabel label, int drift, bool relief) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d centre = f.p + 0.5 * height * up;
  const int levels = std::max(2, static_cast<int>(std::ceil(0.5 * height / res)));
  const Eigen::Vector3d axis = outward_sign * Eigen::Vector3d(f.t.x(), f.t.y(), 0).normalized();
  std::vector<int> prev = ring;
  const std::size_t m = ring.size();
  for (int k = levels - 1; k >= 0; --k) {
    const double frac = double(k) / levels;
    std::vector<int> cur;
    if (k == 0) {
      Eigen::Vector3d c = centre;
      if (relief) c += axis * surf.face_displacement(c);
      cur.assign(m, mesh.add_vertex(c.cast<float>()));
    } else {
      for (std::size_t j = 0; j < m; ++j) {
        const Eigen::Vector3d nominal = f.p + profile[j].u * f.l + profile[j].v * up;
        Eigen::Vector3d q = centre + (nominal - centre) * frac;
        if (relief) q += axis * surf.face_displacement(q);
        cur.push_back(mesh.add_vertex(q.cast<float>()));
      }
    }
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t jn = (j + 1) % m;
      mesh.add(prev[j], prev[jn], cur[jn], label, drift);
      if (k != 0) mesh.add(prev[j], cur[jn], cur[j], label, drift);
    }
    prev = cur;
  }
}

// Segment lookup for the junction cut.
struct SegmentIndex {
  double cell = 6.0;
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, int>>> cells;
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(y & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(z & 0x1FFFFF);
  }
  void insert(const MineLayout& layout) {
    for (std::size_t i = 0; i < layout.drifts.size(); ++i) {
      const Drift& d = layout.drifts[i];
      const double pad = 0.5 * d.profile.width_m + d.profile.height_m;
      for (std::size_t k = 1; k < d.centerline.size(); ++k) {
        const Eigen::Vector3d lo = d.centerline[k - 1].cwiseMin(d.centerline[k]).array() - pad;
        const Eigen::Vector3d hi = d.centerline[k - 1].cwiseMax(d.centerline[k]).array() + pad;
        for (auto x = std::int64_t(std::floor(lo.x() / cell)); x <= std::floor(hi.x() / cell); ++x)
          for (auto y = std::int64_t(std::floor(lo.y() / cell)); y <= std::floor(hi.y() / cell);
               ++y)
            for (auto z = std::int64_t(std::floor(lo.z() / cell)); z <= std::floor(hi.z() / cell);
                 ++z)
              cells[key(x, y, z)].emplace_back(static_cast<int>(i), static_cast<int>(k));
      }
    }
  }
  const std::vector<std::pair<int, int>>* find(const Eigen::Vector3d& p) const {
    auto it = cells.find(key(std::int64_t(std::floor(p.x() / cell)),
                             std::int64_t(std::floor(p.y() / cell)),
                             std::int64_t(std::floor(p.z() / cell))));
    return it == cells.end() ? nullptr : &it->second;
  }
};

// Section coordinates of p relative to segment k of d: (t, u, v).
bool segment_coords(const Drift& d, int k, const Eigen::Vector3d& p, double& u, double& v) {
  const Eigen::Vector3d a = d.centerline[k - 1], b = d.centerline[k];
  const Eigen::Vector3d ab = b - a;
  Eigen::Vector3d h(ab.x(), ab.y(), 0);
  const double hl2 = h.squaredNorm();
  if (hl2 < 1e-12) return false;
  const double t = (p - a).dot(h) / hl2;
  if (t < 0.0 || t > 1.0) return false;
  const Eigen::Vector3d q = a + t * ab;
  h /= std::sqrt(hl2);
  u = (p - q).dot(Eigen::Vector3d(-h.y(), h.x(), 0));
  v = p.z() - q.z();
  return true;
}

bool in_void(const Drift& d, int k, const Eigen::Vector3d& p, double margin) {
  double u, v;
  if (!segment_coords(d, k, p, u, v)) return false;
  return std::abs(u) < 0.5 * d.profile.width_m - margin && v > margin &&
         v < d.profile.roof_at(u) - margin;
}

bool in_floor_slab(const Drift& d, int k, const Eigen::Vector3d& p) {
  double u, v;
  if (!segment_coords(d, k, p, u, v)) return false;
  return std::abs(u) < 0.5 * d.profile.width_m && std::abs(v) < 0.6;
}

// A line at (u across, v up) of the drift's frame from `from` to `to` (m along), every 0.5 m.
std::vector<Eigen::Vector3d> drift_line(const Drift& d, double u, double v, double from, double to,
                                        double res) {
  std::vector<Eigen::Vector3d> path;
  const int n = std::max(1, static_cast<int>(std::ceil((to - from) / 0.5)));
  for (int i = 0; i <= n; ++i) {
    const Frame f = frame_at(d, from + (to - from) * i / n, res);
    path.push_back(f.p + u * f.l + v * Eigen::Vector3d::UnitZ());
  }
  return path;
}

// Posts every 2 m and two rails along the left wall (from before a sump, if there is one).
void add_railings(TriangleMesh& mesh, const Drift& d, double s0, double s1, int index, double res) {
  const auto label = PointLabel::infrastructure;
  const double half = 0.5 * d.profile.width_m;
  const double from = d.sump_depth_m > 0 ? std::max(s0, d.length() - d.sump_length_m - 4.0) : s0;
  const double u = -(half - 0.5);
  for (double s = from; s <= s1; s += 2.0) {
    const Frame f = frame_at(d, s, res);
    Eigen::Matrix3d ax;
    ax.col(0) = Eigen::Vector3d(f.l.y(), -f.l.x(), 0) * 0.03;
    ax.col(1) = f.l * 0.03;
    ax.col(2) = Eigen::Vector3d(0, 0, 0.55);
    add_box(mesh, f.p + u * f.l + Eigen::Vector3d(0, 0, 0.55), ax, label, index);
  }
  add_tube(mesh, drift_line(d, u, 0.55, from, s1, res), 0.025, 6, label, index);
  add_tube(mesh, drift_line(d, u, 1.05, from, s1, res), 0.025, 6, label, index);
}

// Bolt plates on the arch every 1.5 m, five across, sunk 3 cm into the rock surface.
void add_rock_bolts(TriangleMesh& mesh, const Drift& d, const DriftSurface& surf, double s0,
                    double s1, int index, double res) {
  static constexpr double angles[5] = {0.35, 0.95, 1.5708, 2.19, 2.79};
  const double half = 0.5 * d.profile.width_m;
  for (double s = s0 + 0.75; s < s1 - 0.3; s += 1.5) {
    const Frame f = frame_at(d, s, res);
    for (double th : angles) {
      ProfileVertex pv{
          -half * std::cos(th),
          d.profile.wall_height_m + (d.profile.height_m - d.profile.wall_height_m) * std::sin(th),
          0, 0, false};
      Eigen::Vector2d n(-std::cos(th) / half,
                        std::sin(th) / (d.profile.height_m - d.profile.wall_height_m));
      n.normalize();
      pv.nu = n.x();
      pv.nv = n.y();
      const Eigen::Vector3d nw = pv.nu * f.l + pv.nv * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d at = surf.surface(f, pv, s) - nw * 0.03;
      Eigen::Matrix3d ax;
      const Eigen::Vector3d t = Eigen::Vector3d(f.t.x(), f.t.y(), 0).normalized();
      ax.col(0) = t * 0.08;
      ax.col(1) = nw.cross(t).normalized() * 0.08;
      ax.col(2) = nw * 0.035;
      add_box(mesh, at, ax, PointLabel::infrastructure, index);
    }
  }
}

// A ventilation door 1.5 m before the drift's end: its profile, slightly shrunk, capped.
void add_door(TriangleMesh& mesh, const Drift& d, const DriftSurface& surf,
              const std::vector<ProfileVertex>& profile, int index, double res) {
  const Frame f = frame_at(d, d.length() - 1.5, res);
  std::vector<ProfileVertex> shrunk = profile;
  for (auto& pv : shrunk) {
    pv.u *= 0.97;
    pv.v = 0.05 + pv.v * 0.97;
  }
  std::vector<int> ring;
  for (const auto& pv : shrunk)
    ring.push_back(
        mesh.add_vertex((f.p + pv.u * f.l + pv.v * Eigen::Vector3d::UnitZ()).cast<float>()));
  add_cap(mesh, ring, surf, f, shrunk, 1.0, d.profile.height_m, 0.5, PointLabel::infrastructure,
          index, false);
}

// A loader parked in the middle of the drift: body, cab, bucket and four wheels.
void add_equipment(TriangleMesh& mesh, const Drift& d, double s0, double s1, int index,
                   double res) {
  const double half = 0.5 * d.profile.width_m;
  const Frame f = frame_at(d, 0.5 * (s0 + s1), res);
  const Eigen::Vector3d t = Eigen::Vector3d(f.t.x(), f.t.y(), 0).normalized();
  const Eigen::Vector3d base = f.p - (half - 1.6) * f.l;
  const auto box = [&](double along, double across, double up, double hl, double hw, double hh) {
    Eigen::Matrix3d ax;
    ax.col(0) = t * hl;
    ax.col(1) = f.l * hw;
    ax.col(2) = Eigen::Vector3d(0, 0, hh);
    add_box(mesh, base + along * t + across * f.l + Eigen::Vector3d(0, 0, up), ax,
            PointLabel::infrastructure, index);
  };
  box(0.0, 0.0, 1.3, 3.4, 1.2, 0.65);    // body
  box(-1.6, 0.5, 2.35, 0.8, 0.55, 0.4);  // cab
  box(3.9, 0.0, 0.9, 0.5, 1.3, 0.45);    // bucket
  for (double a : {-2.3, 2.0})
    for (double c : {-1.0, 1.0}) box(a, c, 0.65, 0.65, 0.3, 0.65);  // wheels
}

void add_infrastructure(TriangleMesh& mesh, const Drift& d, const MineLayout& layout,
                        const DriftSurface& surf, const std::vector<ProfileVertex>& profile,
                        int index, double res) {
  const Infrastructure& in = d.infra;
  const double half = 0.5 * d.profile.width_m;
  const double s0 = d.parent >= 0 ? 0.5 * layout.drifts[d.parent].profile.width_m + 0.6 : 0.5;
  const double s1 = d.length() - (d.cap_end ? 0.6 : 0.0);
  if (s1 - s0 < 2.0) return;
  const auto line = [&](double u, double v) { return drift_line(d, u, v, s0, s1, res); };
  const auto label = PointLabel::infrastructure;
  if (in.pipes) {
    add_tube(mesh, line(-(half - 0.35), 2.6), 0.08, 8, label, index);
    add_tube(mesh, line(-(half - 0.4), 2.25), 0.05, 6, label, index);
  }
  if (in.cables) add_tube(mesh, line(half - 0.25, 2.2), 0.03, 6, label, index);
  if (in.vent_duct) add_tube(mesh, line(0.9, d.profile.height_m - 0.95), 0.38, 12, label, index);
  if (in.rails) {
    add_tube(mesh, line(0.55, 0.07), 0.05, 4, label, index);
    add_tube(mesh, line(-0.55, 0.07), 0.05, 4, label, index);
  }
  if (in.railings) add_railings(mesh, d, s0, s1, index, res);
  if (in.rock_bolts) add_rock_bolts(mesh, d, surf, s0, s1, index, res);
  if (in.door) add_door(mesh, d, surf, profile, index, res);
  if (in.equipment) add_equipment(mesh, d, s0, s1, index, res);
}

}  // namespace

bool inside_nominal_void(const Drift& d, const Eigen::Vector3d& p, double margin) {
  for (std::size_t k = 1; k < d.centerline.size(); ++k)
    if (in_void(d, static_cast<int>(k), p, margin)) return true;
  return false;
}

Mine build_mine(const MineLayout& layout, const MeshConfig& config, std::uint64_t seed) {
  if (layout.drifts.empty()) throw std::invalid_argument("build_mine: the layout has no drifts");
  if (!(config.resolution_m >= 0.03 && config.resolution_m <= 2.0))
    throw std::invalid_argument("build_mine: resolution_m must be in [0.03, 2] m");
  Mine mine;
  mine.layout = layout;
  TriangleMesh& mesh = mine.mesh;
  std::vector<Part> parts;
  const double res = config.resolution_m;
  for (std::size_t i = 0; i < layout.drifts.size(); ++i) {
    const Drift& d = layout.drifts[i];
    if (d.centerline.size() < 2 || d.length() < 1.0)
      throw std::invalid_argument("build_mine: drift '" + d.name + "' is shorter than 1 m");
    const int index = static_cast<int>(i);
    const DriftSurface surf(d, config.relief, seed, index);
    const std::vector<ProfileVertex> profile = make_profile(d.profile, res);
    const std::size_t m = profile.size();
    const double len = d.length();
    const int stations = static_cast<int>(std::ceil(len / res)) + 1;
    const int base = static_cast<int>(mesh.vertices.size());
    Frame first{}, last{};
    for (int k = 0; k < stations; ++k) {
      const double s = len * k / (stations - 1);
      const Frame f = frame_at(d, s, res);
      if (k == 0) first = f;
      last = f;
      for (const auto& pv : profile) mesh.add_vertex(surf.surface(f, pv, s).cast<float>());
    }
    for (int k = 0; k + 1 < stations; ++k)
      for (std::size_t j = 0; j < m; ++j) {
        const std::size_t jn = (j + 1) % m;
        const int a = base + k * static_cast<int>(m) + static_cast<int>(j);
        const int b = base + k * static_cast<int>(m) + static_cast<int>(jn);
        const Part part = profile[j].floor && profile[jn].floor ? Part::floor : Part::wall;
        mesh.add(a, a + static_cast<int>(m), b + static_cast<int>(m), PointLabel::rock, index);
        mesh.add(a, b + static_cast<int>(m), b, PointLabel::rock, index);
        parts.push_back(part);
        parts.push_back(part);
      }
    const auto ring_of = [&](int k) {
      std::vector<int> ring(m);
      for (std::size_t j = 0; j < m; ++j)
        ring[j] = base + k * static_cast<int>(m) + static_cast<int>(j);
      return ring;
    };
    if (d.cap_end)
      add_cap(mesh, ring_of(stations - 1), surf, last, profile, 1.0, d.profile.height_m, res,
              PointLabel::rock, index, true);
    if (d.parent < 0)
      add_cap(mesh, ring_of(0), surf, first, profile, -1.0, d.profile.height_m, res,
              PointLabel::rock, index, true);
    parts.resize(mesh.size(), Part::cap);
    add_infrastructure(mesh, d, layout, surf, profile, index, res);
    parts.resize(mesh.size(), Part::infra);
  }

  // Cut openings where drifts meet: drop triangles that lie inside another drift's void.
  SegmentIndex index;
  index.insert(layout);
  TriangleMesh kept;
  kept.vertices = mesh.vertices;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d c =
        ((mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0f)
            .cast<double>();
    const int own = mesh.drift_ids[t];
    bool drop = false;
    if (const auto* cands = index.find(c)) {
      for (const auto& [j, k] : *cands) {
        if (j == own) continue;
        const Drift& other = layout.drifts[j];
        switch (parts[t]) {
          case Part::floor:
            drop = j < own && in_floor_slab(other, k, c);
            break;
          case Part::infra:
            drop = j < own && in_void(other, k, c, 0.0);
            break;
          default:
            drop = in_void(other, k, c, 0.02);
            break;
        }
        if (drop) break;
      }
    }
    if (!drop) kept.add(tri[0], tri[1], tri[2], mesh.labels[t], own);
  }
  mine.mesh = std::move(kept);
  return mine;
}

}  // namespace adit::sim
