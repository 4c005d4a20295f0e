#include "adit/localize/drift_search.hpp"

#include <algorithm>
#include <cmath>

#include "adit/registration/icp.hpp"
#include "adit/registration/parallel.hpp"

namespace adit::localize {

namespace {

struct Candidate {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  int hits = 0;        ///< probes on mapped surface facing their way (coarse cells)
  double support = 0;  ///< once settled: the probes' support on the surface's planes
};

// The rotation taking unit vector a onto unit vector b (any, when they are opposite).
Eigen::Matrix3d rotation_onto(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

// The yaw about z taking a's horizontal direction onto b's; nullopt when either is steep.
std::optional<Eigen::Matrix3d> yaw_onto(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector2d ha = a.head<2>(), hb = b.head<2>();
  if (ha.norm() < 0.5 || hb.norm() < 0.5) return std::nullopt;
  const double yaw = std::atan2(hb.y(), hb.x()) - std::atan2(ha.y(), ha.x());
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// The turns that put the scan's axis on a place's axis: both ways along it and, for a
// 6-DoF search, rolled about it; gravity-aligned, only yaw.
std::vector<Eigen::Matrix3d> turns(const DriftAxis& scan, const DriftAxis& place,
                                   bool gravity_aligned, int roll_steps) {
  std::vector<Eigen::Matrix3d> out;
  for (double sign : {1.0, -1.0}) {
    const Eigen::Vector3d target = sign * place.axis;
    if (gravity_aligned) {
      if (auto R = yaw_onto(scan.axis, target)) out.push_back(*R);
      continue;
    }
    const Eigen::Matrix3d R0 = rotation_onto(scan.axis, target);
    for (int k = 0; k < roll_steps; ++k)
      out.push_back(Eigen::AngleAxisd(2 * M_PI * k / roll_steps, target).toRotationMatrix() * R0);
  }
  return out;
}

bool same_place(const Candidate& a, const Candidate& b, const Eigen::Vector3d& anchor,
                const DriftSearchConfig& c) {
  const double dt = (a.T * anchor - b.T * anchor).norm();
  const double dr = Eigen::AngleAxisd(a.T.linear().transpose() * b.T.linear()).angle();
  return dt < c.distinct_translation && dr * 180 / M_PI < c.distinct_rotation_deg;
}

// Scan points with their normals (scan frame).
using Probes = std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>;

// About `count` of the scan's points with a normal, evenly strided.
Probes probes(const DriftQuery& query, int count) {
  Probes out;
  const std::size_t stride =
      std::max<std::size_t>(1, query.points.size() / static_cast<std::size_t>(std::max(1, count)));
  for (std::size_t i = 0; i < query.points.size(); i += stride)
    if (query.normals[i].allFinite())
      out.emplace_back(query.points[i].cast<double>(), query.normals[i].cast<double>());
  return out;
}

// The probes' summed support on the surface's planes at pose T.
double plane_support(const Eigen::Isometry3d& T, const Probes& probe, const SurfaceCells& planes,
                     const DriftSearchConfig& cfg) {
  const double min_cos = std::cos(cfg.settle_normal_deg * M_PI / 180);
  double s = 0;
  for (const auto& [x, n] : probe) s += planes.support(T * x, T.linear() * n, min_cos);
  return s;
}

// Settles a candidate into the drift's cross-section: a climb over shifts along and
// across the drift's axis and (6-DoF) rolls about it, taking the move that raises the
// probes' support most until none does, then again at half the step. A place's centre is
// the drift's; the sensor's, which the scan was hung from, can be a metre or two off it.
Candidate settle(Candidate c, const Eigen::Vector3d& anchor, const Eigen::Vector3d& axis,
                 const Probes& probe, const SurfaceCells& planes, bool gravity_aligned,
                 const DriftSearchConfig& cfg) {
  auto support = [&](const Eigen::Isometry3d& T) { return plane_support(T, probe, planes, cfg); };
  const Eigen::Vector3d a = (c.T.linear() * axis).normalized();
  const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
  double best = support(c.T);
  double step = cfg.settle_step, roll = cfg.settle_roll_deg * M_PI / 180;
  for (int level = 0; level < cfg.settle_levels; ++level, step *= 0.5, roll *= 0.5) {
    std::vector<Eigen::Isometry3d> moves;
    for (const Eigen::Vector3d& d : {a, u, v}) {
      for (const double s : {step, -step}) moves.emplace_back(Eigen::Translation3d(s * d));
    }
    if (!gravity_aligned)
      for (const double r : {roll, -roll}) moves.emplace_back(Eigen::AngleAxisd(r, a));
    for (int m = 0; m < cfg.settle_moves; ++m) {
      const Eigen::Vector3d p = c.T * anchor;  // rolls turn about the scan's anchor
      Eigen::Isometry3d next = c.T;
      bool moved = false;
      for (const Eigen::Isometry3d& D : moves) {
        const Eigen::Isometry3d T = Eigen::Translation3d(p) * D * Eigen::Translation3d(-p) * c.T;
        const double s = support(T);
        if (s > best) best = s, next = T, moved = true;
      }
      if (!moved) break;
      c.T = next;
    }
  }
  c.support = best;
  return c;
}

}  // namespace

// The scan's place: its axis around the sensor, which sits inside the drift; without a
// trajectory, the drift's centre found from the point nearest the scan's centroid.
std::optional<DriftAxis> scan_place(const DriftQuery& query, const DriftSearchConfig& config) {
  const registration::Points& scan = query.points;
  auto around = [&](const Eigen::Vector3f& c) {
    std::vector<int> near;
    const float r2 = static_cast<float>(config.axis_radius * config.axis_radius);
    for (std::size_t i = 0; i < scan.size(); ++i)
      if ((scan[i] - c).squaredNorm() <= r2) near.push_back(static_cast<int>(i));
    return drift_axis(scan, query.normals, near);
  };
  std::optional<DriftAxis> own;
  if (query.sensor) {
    own = around(*query.sensor);
    if (own) own->centre = query.sensor->cast<double>();
    return own;
  }
  Eigen::Vector3f c =
      *std::min_element(scan.begin(), scan.end(), [&](const auto& a, const auto& b) {
        return (a - query.centroid).squaredNorm() < (b - query.centroid).squaredNorm();
      });
  for (int it = 0; it < config.centre_iterations; ++it) {
    own = around(c);
    if (!own) break;
    c = own->centre.cast<float>();
  }
  return own;
}

std::vector<Eigen::Isometry3d> drift_hypotheses(const DriftQuery& query, const DriftMap& map,
                                                bool gravity_aligned,
                                                const DriftSearchConfig& config) {
  const registration::Points& scan = query.points;
  const std::vector<DriftAxis>& places = map.places;
  if (scan.empty() || places.empty()) return {};
  const std::optional<DriftAxis> own = scan_place(query, config);
  if (!own) return {};
  const Eigen::Vector3f anchor = own->centre.cast<float>();

  const Probes probe = probes(query, config.score_points);
  const double min_cos = std::cos(config.hit_normal_deg * M_PI / 180);

  // Score every turn at every place (one place per chunk, so the order never depends on
  // the thread count).
  std::vector<std::vector<Candidate>> scored(places.size());
  registration::detail::parallel_chunks(
      static_cast<int>(places.size()), config.num_threads, [&](int p) {
        const DriftAxis& place = places[static_cast<std::size_t>(p)];
        for (const Eigen::Matrix3d& R : turns(*own, place, gravity_aligned, config.roll_steps)) {
          Candidate c;
          c.T.linear() = R;
          c.T.translation() = place.centre - R * own->centre;
          for (const auto& [x, n] : probe) c.hits += map.surface.agrees(c.T * x, R * n, min_cos);
          scored[static_cast<std::size_t>(p)].push_back(c);
        }
      });
  std::vector<Candidate> all;
  for (auto& s : scored) all.insert(all.end(), s.begin(), s.end());
  std::stable_sort(all.begin(), all.end(),
                   [](const Candidate& a, const Candidate& b) { return a.hits > b.hits; });

  // The best settled into the cross-section and ranked again, on more of the scan.
  const Eigen::Vector3d a = anchor.cast<double>();
  all.resize(std::min(all.size(), static_cast<std::size_t>(std::max(0, config.settle_candidates))));
  const Probes ranking = probes(query, config.rank_points);
  registration::detail::parallel_chunks(
      static_cast<int>(all.size()), config.num_threads, [&](int i) {
        Candidate& c = all[static_cast<std::size_t>(i)];
        c = settle(c, a, own->axis, probe, map.planes, gravity_aligned, config);
        c.support = plane_support(c.T, ranking, map.planes, config);
      });
  std::stable_sort(all.begin(), all.end(),
                   [](const Candidate& x, const Candidate& y) { return x.support > y.support; });
  if (query.rival_of) {  // look-alikes only: elsewhere, and about as well supported
    const Candidate found{*query.rival_of, 0,
                          plane_support(*query.rival_of, ranking, map.planes, config)};
    std::erase_if(all, [&](const Candidate& c) {
      return c.support < config.rival_share * found.support || same_place(found, c, a, config);
    });
  }

  std::vector<Candidate> best;
  for (const auto& c : all) {
    if (static_cast<int>(best.size()) >= config.max_hypotheses) break;
    if (std::none_of(best.begin(), best.end(),
                     [&](const Candidate& b) { return same_place(b, c, a, config); }))
      best.push_back(c);
  }

  // Each refined in two stages of correspondence distance.
  std::vector<Eigen::Isometry3d> out(best.size());
  registration::detail::parallel_chunks(
      static_cast<int>(best.size()), config.num_threads, [&](int i) {
        registration::IcpConfig ic;
        ic.max_iterations = config.refine_iterations;
        Eigen::Isometry3d& T = out[static_cast<std::size_t>(i)];
        T = best[static_cast<std::size_t>(i)].T;
        for (const double d : {config.refine_distance, 0.5 * config.refine_distance}) {
          ic.max_correspondence_distance = d;
          T = registration::align_icp(query.icp_points, map.index, map.normals, T, ic)
                  .T_target_source;
        }
      });
  return out;
}

}  // namespace adit::localize
