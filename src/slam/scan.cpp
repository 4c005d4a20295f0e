#include "adit/slam/scan.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unordered_map>

#include "adit/io/atomic_write.hpp"
#include "adit/io/tum.hpp"
#include "adit/io/write.hpp"
#include "adit/slam/frames.hpp"
#include "adit/slam/voxel_hash.hpp"

namespace adit::slam {
namespace {

namespace fs = std::filesystem;

}  // namespace

ScanResult run_scan(const fs::path& frames_dir, const fs::path& imu_csv, const ScanConfig& config,
                    const ScanProgress& progress) {
  if (!(config.cloud_voxel > 0.001) || !(config.cloud_max_range > 0))
    throw std::invalid_argument("scan: cloud_voxel must be > 1 mm and cloud_max_range > 0");
  const FrameList list = list_frames(frames_dir);
  std::vector<ImuSample> imu;
  if (!imu_csv.empty()) imu = read_imu_csv(imu_csv);
  ScanResult result;
  result.imu = !imu.empty();
  result.time_source = list.time_source;
  Odometry odo(config.odometry, std::move(imu));
  std::unordered_map<Eigen::Vector3i, std::size_t, VoxelHash> cells;
  const double r2 = config.cloud_max_range * config.cloud_max_range;
  double seconds = 0;
  for (std::size_t i = 0; i < list.files.size(); ++i) {
    const PointCloud frame = read_frame(list.files[i]);
    const auto t0 = std::chrono::steady_clock::now();
    const OdometryFrame& f = odo.process(frame, list.times[i]);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& p : odo.last_points()) {
      if (p.squaredNorm() > r2) continue;
      const Eigen::Vector3d q = odo.last_points_pose() * p;
      const Eigen::Vector3i k = (q / config.cloud_voxel).array().floor().cast<int>();
      if (cells.emplace(k, result.cloud.points.size()).second) {
        result.cloud.points.push_back(q.cast<float>());
        result.cloud.time.push_back(f.t);
      }
    }
    if (progress) progress(i + 1, list.files.size());
  }
  result.frames = odo.frames();
  for (const auto& f : result.frames) result.trajectory.poses.push_back({f.t, f.T_odom_sensor});
  result.stretches = degenerate_stretches(result.frames);
  result.distance_m = path_length(result.frames);
  result.seconds = seconds;
  result.frames_per_second =
      seconds > 0 ? static_cast<double>(result.frames.size()) / seconds : 0.0;
  result.map_voxels = odo.map().num_voxels();
  return result;
}

std::string scan_report_json(const ScanResult& r) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["format"] = "adit-scan-report";
  j["version"] = 1;
  j["frames"] = r.frames.size();
  j["imu"] = r.imu;
  j["time_source"] = r.time_source;
  j["distance_m"] = r.distance_m;
  j["duration_s"] = r.frames.empty() ? 0.0 : r.frames.back().t - r.frames.front().t;
  j["odometry_seconds"] = r.seconds;
  j["frames_per_second"] = r.frames_per_second;
  j["cloud_points"] = r.cloud.size();
  j["local_map_voxels"] = r.map_voxels;
  j["frame"] = "scan: the first frame's sensor frame (x forward, y left, z up), metres";
  ordered_json st = ordered_json::array();
  double degenerate_m = 0;
  for (const auto& s : r.stretches) {
    ordered_json axes = ordered_json::array();
    for (auto a : s.axes) axes.push_back(std::string(registration::pose_axis_name(a)));
    const Eigen::Vector3d a = r.frames[s.first_frame].T_odom_sensor.translation();
    const Eigen::Vector3d b = r.frames[s.last_frame].T_odom_sensor.translation();
    st.push_back({{"first_frame", s.first_frame},
                  {"last_frame", s.last_frame},
                  {"t0", s.t0},
                  {"t1", s.t1},
                  {"length_m", s.length_m},
                  {"from", {a.x(), a.y(), a.z()}},
                  {"to", {b.x(), b.y(), b.z()}},
                  {"weak_axes", axes}});
    degenerate_m += s.length_m;
  }
  j["degenerate_distance_m"] = degenerate_m;
  j["degenerate_stretches"] = st;
  ordered_json per = ordered_json::array();
  for (const auto& f : r.frames) {
    ordered_json axes = ordered_json::array();
    for (auto a : f.weak_axes) axes.push_back(std::string(registration::pose_axis_name(a)));
    per.push_back({{"t", f.t},
                   {"degenerate", f.degenerate},
                   {"weak_axes", axes},
                   {"min_eigenvalue", f.min_eigenvalue},
                   {"points", f.points},
                   {"inliers", f.inliers},
                   {"rmse_m", f.rmse},
                   {"threshold_m", f.threshold}});
  }
  j["per_frame"] = per;
  return j.dump(2);
}

void write_scan(const fs::path& out_dir, const ScanResult& result, const ScanConfig& config) {
  const auto fmt = io::parse_format(config.cloud_format);
  if (!fmt || (*fmt != io::Format::las && *fmt != io::Format::ply && *fmt != io::Format::pcd))
    throw std::invalid_argument("scan: cloud format '" + config.cloud_format +
                                "' is not las, ply or pcd");
  fs::create_directories(out_dir);
  io::write_tum(out_dir / "trajectory.tum", result.trajectory);
  io::write_cloud(out_dir / ("cloud." + config.cloud_format), result.cloud, *fmt);
  io::write_atomically(out_dir / "report.json",
                       [&](std::ostream& out) { out << scan_report_json(result) << '\n'; });
}

}  // namespace adit::slam
