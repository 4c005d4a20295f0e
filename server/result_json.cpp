#include "result_json.hpp"

#include <cmath>

namespace adit::server {
namespace {

using nlohmann::json;

json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

template <class Derived>
json rows(const Eigen::MatrixBase<Derived>& m) {
  json out = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(num(m(r, c)));
    out.push_back(std::move(row));
  }
  return out;
}

json timed_pose_json(const localize::TimedPose& p) {
  return json{{"t", num(p.t)},
              {"pose_map", pose_map_json(p.T_map_sensor)},
              {"pose_crs", grid_pose_json(p.grid)}};
}

}  // namespace

json reason_json(localize::Reason reason) {
  switch (reason) {
    case localize::Reason::none:
      return nullptr;
    case localize::Reason::ambiguous:
      return "ambiguous";
    case localize::Reason::degenerate:
      return "degenerate";
    case localize::Reason::no_overlap:
      return "no_overlap";
    case localize::Reason::too_few_points:
      return "too_few_points";
    case localize::Reason::timeout:
      return "timeout";
  }
  return "unknown";
}

json pose_map_json(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d t = T.translation();
  const Eigen::Quaterniond q(T.rotation());
  return json{{"position", {num(t.x()), num(t.y()), num(t.z())}},
              {"quaternion_xyzw", {num(q.x()), num(q.y()), num(q.z()), num(q.w())}},
              {"matrix", rows(T.matrix())}};
}

json grid_pose_json(const localize::GridPose& p) {
  return json{{"crs", p.crs},
              {"easting", num(p.easting)},
              {"northing", num(p.northing)},
              {"height", num(p.height)},
              {"latitude", num(p.latitude_deg)},
              {"longitude", num(p.longitude_deg)},
              {"heading_grid_deg", num(p.heading_grid_deg)},
              {"heading_true_deg", num(p.heading_true_deg)},
              {"convergence_deg", num(p.convergence_deg)},
              {"height_datum", p.height_datum}};
}

json result_json(const localize::LocalizationResult& r, bool with_trajectory,
                 const std::vector<localize::StageTime>& extra_timing) {
  json hypotheses = json::array();
  int rank = 1;
  for (const auto& h : r.hypotheses) {
    hypotheses.push_back(json{{"rank", rank++},
                              {"pose_map", pose_map_json(h.T_map_scan)},
                              {"score", num(h.score)},
                              {"fitness", num(h.fitness)},
                              {"inlier_rmse_m", num(h.inlier_rmse_m)},
                              {"inliers", h.inliers},
                              {"free_space_violation", num(h.free_space_violation)}});
  }
  json timing = json::object();
  double total = r.total_ms;
  for (const auto& s : extra_timing) {
    timing[s.stage] = num(s.ms);
    total += s.ms;
  }
  for (const auto& s : r.timing) timing[s.stage] = num(s.ms);
  timing["total"] = num(total);

  json out{{"map", r.map_name},
           {"map_version", r.map_version},
           {"localized", r.localized},
           {"reason", reason_json(r.reason)},
           {"detail", r.detail},
           {"pose_map", pose_map_json(r.T_map_scan)},
           {"pose_crs", grid_pose_json(r.pose_grid)},
           {"quality",
            {{"measured",
              {{"scan_spacing_m", num(r.quality.measured.scan_spacing_m)},
               {"scan_noise_m", num(r.quality.measured.scan_noise_m)},
               {"map_noise_m", num(r.quality.measured.map_noise_m)},
               {"scan_residual_m", num(r.quality.measured.scan_residual_m)},
               {"map_residual_m", num(r.quality.measured.map_residual_m)},
               {"fit_sigma_m", num(r.quality.measured.fit_sigma_m)},
               {"band_m", num(r.quality.measured.band_m)},
               {"band_seen_m", num(r.quality.measured.band_seen_m)}}},
             {"inlier_rmse_m", num(r.quality.inlier_rmse_m)},
             {"fitness", num(r.quality.fitness)},
             {"inliers", r.quality.inliers},
             {"covariance", rows(r.quality.covariance)},
             {"degenerate_directions", r.quality.degenerate_directions}}},
           {"hypotheses", std::move(hypotheses)},
           {"ambiguity_ratio", num(r.ambiguity_ratio)},
           {"timing_ms", std::move(timing)}};
  if (with_trajectory) {
    const std::size_t n = r.trajectory.size();
    const std::size_t stride =
        n <= kMaxEchoedPoses ? 1 : (n + kMaxEchoedPoses - 2) / (kMaxEchoedPoses - 1);
    json traj = json::array();
    for (std::size_t i = 0; i < n; i += stride) traj.push_back(timed_pose_json(r.trajectory[i]));
    if (n > 0 && (n - 1) % stride != 0) traj.push_back(timed_pose_json(r.trajectory.back()));
    out["trajectory_crs"] = std::move(traj);
    out["trajectory_poses"] = n;
    out["trajectory_stride"] = stride;
    out["pose_latest_crs"] = r.latest ? timed_pose_json(*r.latest) : json(nullptr);
  }
  return out;
}

}  // namespace adit::server
