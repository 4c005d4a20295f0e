#include "adit/localize/drift_search.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "adit/registration/downsample.hpp"
#include "adit/registration/icp.hpp"
#include "adit/registration/parallel.hpp"

namespace adit::localize {

namespace {

struct Candidate {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  int hits = 0;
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

// From a wall point to its drift's centre: the surface's centroid within the radius,
// recomputed around itself.
std::optional<DriftAxis> centre_of_drift(const registration::PointIndex& map,
                                         const registration::Normals& normals, Eigen::Vector3f c,
                                         const DriftSearchConfig& config) {
  std::vector<registration::Neighbor> nb;
  std::vector<int> near;
  std::optional<DriftAxis> d;
  for (int it = 0; it < config.centre_iterations; ++it) {
    map.radius(c, static_cast<float>(config.axis_radius), nb);
    near.clear();
    for (const auto& n : nb) near.push_back(n.index);
    d = drift_axis(map.points(), normals, near);
    if (!d) break;
    c = d->centre.cast<float>();
  }
  return d;
}

}  // namespace

SurfaceCells::SurfaceCells(const registration::Points& points, const registration::Normals& normals,
                           double voxel)
    : voxel_(voxel) {
  for (std::size_t i = 0; i < points.size() && i < normals.size(); ++i)
    if (normals[i].allFinite())
      normals_.try_emplace(voxel_key(points[i].cast<double>(), voxel), Eigen::Vector3f::Zero())
          .first->second += normals[i];
  for (auto& [key, n] : normals_)
    if (n.norm() > 0) n.normalize();
}

bool SurfaceCells::agrees(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                          double min_cos) const {
  const auto it = normals_.find(voxel_key(p, voxel_));
  return it != normals_.end() && it->second.cast<double>().dot(n) >= min_cos;
}

std::optional<DriftAxis> drift_axis(const registration::Points& points,
                                    const registration::Normals& normals,
                                    const std::vector<int>& near) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i : near) {
    const Eigen::Vector3d m = normals[static_cast<std::size_t>(i)].cast<double>();
    if (!m.allFinite()) continue;
    scatter += m * m.transpose();
    sum += points[static_cast<std::size_t>(i)].cast<double>();
    ++n;
  }
  if (n < 10) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  DriftAxis d;
  d.centre = sum / n;
  d.axis = eig.eigenvectors().col(0).normalized();
  return d;
}

std::vector<DriftAxis> drift_places(const registration::PointIndex& map,
                                    const registration::Normals& map_normals,
                                    const DriftSearchConfig& config) {
  // One start per cell of the map's surface: the point nearest the cell's centre.
  registration::DownsampleConfig cells;
  cells.voxel_size = static_cast<float>(config.place_spacing);
  cells.isolated.enabled = false;
  const auto& pts = map.points();
  const registration::Points starts = registration::downsample(pts, cells).points;
  // The centre of the drift around each start: the surface's centroid within the radius,
  // recomputed around itself (a tube's centroid lies on its axis). One start per chunk, so
  // the places never depend on the thread count.
  std::vector<std::optional<DriftAxis>> centred(starts.size());
  registration::detail::parallel_chunks(
      static_cast<int>(starts.size()), config.threads, [&](int i) {
        centred[static_cast<std::size_t>(i)] =
            centre_of_drift(map, map_normals, starts[static_cast<std::size_t>(i)], config);
      });
  std::vector<DriftAxis> out;
  const double again = 0.5 * config.place_spacing;
  for (const auto& d : centred)
    if (d && std::none_of(out.begin(), out.end(), [&](const DriftAxis& o) {
          return (o.centre - d->centre).norm() < again;
        }))
      out.push_back(*d);
  return out;
}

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

  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> probe;  // evenly strided, with normals
  const std::size_t stride =
      std::max<std::size_t>(1, scan.size() / static_cast<std::size_t>(config.score_points));
  for (std::size_t i = 0; i < scan.size(); i += stride)
    if (query.normals[i].allFinite())
      probe.emplace_back(scan[i].cast<double>(), query.normals[i].cast<double>());
  const double min_cos = std::cos(config.hit_normal_deg * M_PI / 180);

  // Score every turn at every place (one place per chunk, so the order never depends on
  // the thread count).
  std::vector<std::vector<Candidate>> scored(places.size());
  registration::detail::parallel_chunks(
      static_cast<int>(places.size()), config.threads, [&](int p) {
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

  std::vector<Candidate> best;
  const Eigen::Vector3d a = anchor.cast<double>();
  for (const auto& c : all) {
    if (static_cast<int>(best.size()) >= config.max_hypotheses) break;
    if (std::none_of(best.begin(), best.end(),
                     [&](const Candidate& b) { return same_place(b, c, a, config); }))
      best.push_back(c);
  }

  // Each refined in two stages of correspondence distance.
  std::vector<Eigen::Isometry3d> out(best.size());
  registration::detail::parallel_chunks(static_cast<int>(best.size()), config.threads, [&](int i) {
    registration::IcpConfig ic;
    ic.max_iterations = config.refine_iterations;
    Eigen::Isometry3d& T = out[static_cast<std::size_t>(i)];
    T = best[static_cast<std::size_t>(i)].T;
    for (const double d : {config.refine_distance, 0.5 * config.refine_distance}) {
      ic.max_correspondence_distance = d;
      T = registration::align_icp(query.icp_points, map.index, map.normals, T, ic).T_target_source;
    }
  });
  return out;
}

}  // namespace adit::localize
