#include "adit/slam/mapping.hpp"

#include <Eigen/Geometry>
#include <chrono>
#include <set>
#include <stdexcept>

namespace adit::slam {
namespace {

using registration::Matrix6d;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<PoseGraphEdge> odometry_edges(const std::vector<Keyframe>& kfs,
                                          const MappingConfig& c) {
  std::vector<PoseGraphEdge> edges;
  for (std::size_t k = 0; k + 1 < kfs.size(); ++k) {
    const Eigen::Isometry3d d = kfs[k].T_odom_sensor.inverse() * kfs[k + 1].T_odom_sensor;
    const double len = d.translation().norm();
    const double st = c.odometry_sigma_m + c.odometry_sigma_per_m * len;
    const double sr = c.odometry_sigma_rad + c.odometry_sigma_rad_per_m * len;
    Eigen::Matrix<double, 6, 1> sigma;
    const double sy = c.odometry_sigma_rad + c.odometry_yaw_sigma_rad_per_m * len;
    sigma << st, st, st, sr, sr, sy;
    for (auto a : kfs[k].weak_axes) sigma[static_cast<int>(a)] *= c.degenerate_inflation;
    Matrix6d info = Matrix6d::Zero();
    info.diagonal() = sigma.cwiseProduct(sigma).cwiseInverse();
    edges.push_back({k, k + 1, d, info, false});
  }
  return edges;
}

std::vector<AnchorPoint> anchors_from(const std::vector<SurveyedPoint>& survey,
                                      const std::vector<Keyframe>& kfs) {
  if (survey.empty()) return {};
  if (survey.size() < 3)
    throw std::invalid_argument("mapping: " + std::to_string(survey.size()) +
                                " surveyed points; at least 3 are needed to anchor the map");
  Eigen::Matrix3Xd map(3, static_cast<Eigen::Index>(survey.size()));
  Eigen::Matrix3Xd grid(3, map.cols());
  for (std::size_t i = 0; i < survey.size(); ++i) {
    map.col(static_cast<Eigen::Index>(i)) = survey[i].map;
    grid.col(static_cast<Eigen::Index>(i)) = survey[i].grid;
  }
  const Eigen::Vector3d gc = grid.rowwise().mean();  // centred: grid values are large
  const Eigen::Matrix4d T = Eigen::umeyama(grid.colwise() - gc, map, false);
  if (!T.allFinite()) throw std::invalid_argument("mapping: surveyed points are degenerate");
  std::vector<AnchorPoint> out;
  for (const auto& s : survey) {
    std::size_t best = 0;
    double bd = 1e300;
    for (std::size_t k = 0; k < kfs.size(); ++k) {
      const double d = (kfs[k].T_odom_sensor.translation() - s.map).squaredNorm();
      if (d < bd) bd = d, best = k;
    }
    const Eigen::Vector3d world =
        T.topLeftCorner<3, 3>() * (s.grid - gc) + T.topRightCorner<3, 1>();
    out.push_back({best, kfs[best].T_odom_sensor.inverse() * s.map, world});
  }
  return out;
}

Trajectory per_frame(const std::vector<OdometryFrame>& frames, const std::vector<Keyframe>& kfs,
                     const std::vector<Eigen::Isometry3d>& T) {
  Trajectory out;
  std::size_t k = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    while (k + 1 < kfs.size() && kfs[k + 1].frame <= f) ++k;
    out.poses.push_back(
        {frames[f].t, T[k] * kfs[k].T_odom_sensor.inverse() * frames[f].T_odom_sensor});
  }
  return out;
}

}  // namespace

Mapper::Mapper(const MappingConfig& config, std::vector<ImuSample> imu)
    : config_(config),
      odometry_(config.odometry, imu),
      keyframes_(config.keyframes),
      imu_(std::move(imu)) {
  if (config.loop_rounds < 0 || config.degenerate_inflation < 1 || !(config.odometry_sigma_m > 0) ||
      !(config.odometry_sigma_rad > 0) || config.odometry_sigma_per_m < 0 ||
      config.odometry_sigma_rad_per_m < 0 || config.odometry_yaw_sigma_rad_per_m < 0)
    throw std::invalid_argument(
        "mapping: sigmas must be > 0, loop rounds >= 0, degenerate inflation >= 1");
}

void Mapper::add_frame(const PointCloud& frame, double t) {
  const auto t0 = Clock::now();
  const OdometryFrame& f = odometry_.process(frame, t);
  keyframes_.add(f.T_odom_sensor, f.t, odometry_.last_points(), odometry_.last_points_pose(),
                 f.weak_axes);
  odometry_seconds_ += since(t0);
}

MappingResult Mapper::finish(const std::vector<SurveyedPoint>& survey,
                             const MappingProgress& progress) {
  if (odometry_.frames().empty()) throw std::invalid_argument("mapping: no frames were added");
  const auto t0 = Clock::now();
  MappingResult r;
  r.frames = odometry_.frames();
  r.keyframes = keyframes_.take();
  const auto& kfs = r.keyframes;
  for (const auto& k : kfs) r.odometry_poses.push_back(k.T_odom_sensor);
  std::vector<std::optional<Eigen::Vector4d>> planes;
  for (std::size_t k = 0; k < kfs.size(); ++k) {
    FloorPlaneConfig fc = config_.floor;
    fc.seed += k;
    const auto f = fit_floor_plane(kfs[k].points, fc);
    planes.push_back(f ? std::optional<Eigen::Vector4d>(f->plane) : std::nullopt);
    r.floors_found += f ? 1 : 0;
  }
  const std::vector<PoseGraphEdge> odo = odometry_edges(kfs, config_);
  std::vector<FloorConstraint> floors;
  if (config_.floor_constraints)
    floors = floor_constraints(r.odometry_poses, planes, config_.floor_window, config_.same_floor);
  r.floor_constraints = floors.size();
  r.odometry_trajectory = per_frame(r.frames, kfs, r.odometry_poses);
  const std::vector<AnchorPoint> anchors = anchors_from(survey, kfs);
  // Surveyed anchors fix roll and pitch; gravity from an accelerometer with a bias (1 mrad
  // of tilt per 0.01 m/s^2) would only fight them.
  std::vector<GravityPrior> gravity;
  if (config_.gravity_priors && anchors.empty())
    gravity = gravity_priors(imu_, r.odometry_trajectory, kfs, config_.gravity);
  r.gravity_priors = gravity.size();
  r.anchors = anchors.size();
  std::vector<PoseGraphEdge> edges = odo;
  std::vector<Eigen::Isometry3d> current = r.odometry_poses;
  std::set<std::pair<std::size_t, std::size_t>> tested;
  r.graph = optimize_pose_graph(current, edges, floors, gravity, anchors, config_.graph);
  current = r.graph.T_world_node;
  for (int round = 0; round < config_.loop_rounds; ++round) {
    std::size_t accepted = 0;
    // Each candidate once over all rounds and sources; accepted ones become robust edges.
    const auto verify_all = [&](const char* stage, const std::vector<LoopCandidate>& cands,
                                const auto& verify) {
      std::size_t done = 0;
      for (const auto& c : cands) {
        if (progress) progress(stage, ++done, cands.size());
        if (!tested.insert({c.from, c.to}).second) continue;
        LoopResult l = verify(c);
        if (l.accepted) {
          edges.push_back({c.from, c.to, l.T_from_to, l.information, true});
          ++accepted;
        }
        r.loops.push_back(std::move(l));
      }
    };
    const auto cands = loop_candidates(kfs, current, config_.loops);
    verify_all("loop closure", cands,
               [&](const LoopCandidate& c) { return verify_loop(kfs, current, c, config_.loops); });
    if (round == 0 && config_.place_recognition && !kfs.empty()) {
      if (progress) progress("place recognition", 0, 1);
      const PlaceDescriptors places = describe_places(kfs, current, config_.loops, config_.places);
      verify_all("place recognition", place_candidates(kfs, current, places, cands, config_.places),
                 [&](const LoopCandidate& c) {
                   return verify_place(places, current, c, config_.loops, config_.places);
                 });
    }
    if (accepted == 0) break;
    if (progress) progress("pose graph", 0, 1);
    r.graph = optimize_pose_graph(r.odometry_poses, edges, floors, gravity, anchors, config_.graph);
    current = r.graph.T_world_node;
  }
  r.optimized_poses = current;
  std::size_t n = 0;
  for (const auto& e : edges) {
    if (!e.robust) continue;
    const double b =
        edge_error(r.odometry_poses[e.from], r.odometry_poses[e.to], e).head<3>().norm();
    const double a = edge_error(current[e.from], current[e.to], e).head<3>().norm();
    r.loop_error_before_m += b;
    r.loop_error_after_m += a;
    r.loop_error_before_max_m = std::max(r.loop_error_before_max_m, b);
    r.loop_error_after_max_m = std::max(r.loop_error_after_max_m, a);
    ++n;
  }
  if (n > 0) {
    r.loop_error_before_m /= static_cast<double>(n);
    r.loop_error_after_m /= static_cast<double>(n);
  }
  r.trajectory = per_frame(r.frames, kfs, current);
  if (progress) progress("map", 0, 1);
  r.map = assemble_map(kfs, current, config_.assembly);
  r.stretches = degenerate_stretches(r.frames);
  r.odometry_seconds = odometry_seconds_;
  r.backend_seconds = since(t0);
  return r;
}

}  // namespace adit::slam
