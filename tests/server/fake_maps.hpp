#pragma once
// Test doubles for the map side of the server (MapEntry::localize), so that tests of
// routing, parsing, limits, JSON shape and status codes do not depend on localization.
// The double's answer is a pure function of the uploaded scan: the pose's position is
// the scan's centroid (absolute coordinates), so a test can tell which upload a
// response belongs to.

#include <atomic>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>

#include "adit/localize/localizer.hpp"
#include "map_registry.hpp"

namespace adit::test {

/// Scan text in XYZ: n points on a line starting at `start`, 0.1 m apart in x.
inline std::string xyz_scan(int n, double start = 0.0) {
  std::ostringstream out;
  out.precision(12);
  for (int i = 0; i < n; ++i) out << start + 0.1 * i << ' ' << 2.0 << ' ' << -1.0 << '\n';
  return out.str();
}

/// A gate that holds localize calls until opened (to fill the compute queue).
struct Gate {
  std::mutex mutex;
  std::condition_variable cv;
  bool open = false;
  std::atomic<int> waiting{0};
  void wait() {
    std::unique_lock lock(mutex);
    ++waiting;
    cv.wait(lock, [this] { return open; });
    --waiting;
  }
  void release() {
    {
      std::lock_guard lock(mutex);
      open = true;
    }
    cv.notify_all();
  }
};

/// Fewer than 3 points: UnusableInput (422). Fewer than 10: not localized, reason
/// too_few_points. Otherwise localized at the centroid, with `options` echoed into the
/// result (max_hypotheses hypotheses, gravity_aligned as the detail, prior in the grid
/// pose) and the trajectory carried over, so tests can see what reached the localizer.
inline localize::LocalizationResult fake_localize(const PointCloud& scan, const Trajectory& traj,
                                                  const localize::LocalizeOptions& options) {
  if (scan.size() < 3) {
    throw localize::UnusableInput("the scan has " + std::to_string(scan.size()) +
                                  " points; at least 3 are needed");
  }
  localize::LocalizationResult r;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < scan.size(); ++i) c += scan.absolute(i);
  c /= static_cast<double>(scan.size());
  r.T_map_scan.translation() = c;
  r.localized = scan.size() >= 10;
  r.reason = r.localized ? localize::Reason::none : localize::Reason::too_few_points;
  r.detail = options.gravity_aligned ? "gravity_aligned" : "free";
  r.pose_grid.crs = "EPSG:5186";
  r.pose_grid.easting = 200000 + c.x();
  r.pose_grid.northing = 600000 + c.y();
  r.pose_grid.height = c.z();
  r.pose_grid.height_datum = "ellipsoidal";
  if (options.prior) r.pose_grid.heading_grid_deg = options.prior->radius_m;
  r.quality.inliers = static_cast<int>(scan.size());
  r.quality.fitness = 1.0;
  r.quality.covariance.setIdentity();
  r.quality.covariance(5, 5) = std::numeric_limits<double>::infinity();
  r.quality.degenerate_directions = {"yaw"};
  for (int i = 0; i < options.max_hypotheses; ++i) {
    localize::Hypothesis h;
    h.T_map_scan = r.T_map_scan;
    h.score = 1.0 / (1 + i);
    r.hypotheses.push_back(h);
  }
  r.ambiguity_ratio = options.max_hypotheses > 1 ? 0.5 : 0.0;
  for (const auto& p : traj.poses) {
    localize::TimedPose tp;
    tp.t = p.t;
    tp.T_map_sensor = r.T_map_scan * p.T;
    tp.grid = r.pose_grid;
    r.trajectory.push_back(tp);
  }
  if (!r.trajectory.empty()) r.latest = r.trajectory.back();
  r.timing = {{"features", 1.5}, {"registration", 2.5}};
  r.total_ms = 4.0;
  return r;
}

inline server::MapEntry fake_map(const std::string& name, Gate* gate = nullptr) {
  server::MapEntry e;
  e.name = name;
  e.version = "sha256:" + std::string(8, 'a') + name;
  e.info = nlohmann::json{{"crs", {{"code", "EPSG:5186"}}}, {"origin", {200000.0, 600000.0, 0.0}}};
  e.localize = [gate](const PointCloud& s, const Trajectory& t,
                      const localize::LocalizeOptions& o) {
    if (gate != nullptr) gate->wait();
    return fake_localize(s, t, o);
  };
  return e;
}

}  // namespace adit::test
