#include "adit/slam/build.hpp"

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "adit/io/atomic_write.hpp"
#include "adit/io/tum.hpp"
#include "adit/io/write.hpp"
#include "adit/slam/frames.hpp"

namespace adit::slam {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::ordered_json;

ordered_json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

BuildResult run_build(const fs::path& frames_dir, const fs::path& imu_csv,
                      const std::vector<SurveyedPoint>& survey, const BuildConfig& config,
                      const BuildProgress& progress) {
  const auto fmt = io::parse_format(config.cloud_format);
  if (!fmt || (*fmt != io::Format::las && *fmt != io::Format::ply && *fmt != io::Format::pcd))
    throw std::invalid_argument("build: cloud format '" + config.cloud_format +
                                "' is not las, ply or pcd");
  const auto t0 = Clock::now();
  const FrameList list = list_frames(frames_dir);
  std::vector<ImuSample> imu;
  if (!imu_csv.empty()) imu = read_imu_csv(imu_csv);
  BuildResult r;
  r.imu = !imu.empty();
  r.survey_points = survey.size();
  r.time_source = list.time_source;
  r.acquisition_seconds = list.times.back() - list.times.front();
  Mapper mapper(config.mapping, std::move(imu));
  for (std::size_t i = 0; i < list.files.size(); ++i) {
    const auto tr = Clock::now();
    const PointCloud frame = read_frame(list.files[i]);
    r.read_seconds += std::chrono::duration<double>(Clock::now() - tr).count();
    mapper.add_frame(frame, list.times[i]);
    if (progress) progress("odometry", i + 1, list.files.size());
  }
  r.mapping = mapper.finish(survey, progress);
  for (std::size_t i = 0; i < r.mapping.map.points.size(); ++i) {
    r.map.points.push_back(r.mapping.map.points[i].cast<float>());
    r.map.time.push_back(r.mapping.map.time[i]);
  }
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

namespace {

ordered_json keyframes_json(const MappingResult& m) {
  ordered_json kfs = ordered_json::array();
  for (std::size_t k = 0; k < m.keyframes.size(); ++k) {
    const auto& kf = m.keyframes[k];
    kfs.push_back({{"t", kf.t},
                   {"frame", kf.frame},
                   {"path_m", kf.path_m},
                   {"spacing_m", kf.spacing_m},
                   {"points", kf.points.size()},
                   {"degenerate", kf.degenerate},
                   {"odometry", vec(m.odometry_poses[k].translation())},
                   {"optimized", vec(m.optimized_poses[k].translation())}});
  }
  return kfs;
}

ordered_json loops_json(const MappingResult& m) {
  std::size_t accepted = 0;
  ordered_json acc = ordered_json::array(), rej = ordered_json::array();
  for (const auto& l : m.loops) {
    ordered_json e = {{"from", l.candidate.from},
                      {"to", l.candidate.to},
                      {"source", loop_source_name(l.candidate.source)},
                      {"path_gap_m", l.candidate.path_gap_m},
                      {"distance_m", l.candidate.distance_m},
                      {"fitness", l.fitness},
                      {"rmse_m", l.rmse_m},
                      {"correction_m", l.correction_m},
                      {"min_eigenvalue", l.min_eigenvalue},
                      {"degenerate", l.degenerate}};
    if (l.candidate.source == LoopSource::place_recognition) {
      e["descriptor_distance"] = l.candidate.descriptor_distance;
      e["ambiguity_ratio"] = l.ambiguity_ratio;
    }
    if (l.accepted) {
      ++accepted;
      acc.push_back(e);
    } else {
      e["reason"] = l.reason;
      rej.push_back(e);
    }
  }
  return {{"accepted_count", accepted},
          {"rejected_count", m.loops.size() - accepted},
          {"loop_error_before_m", m.loop_error_before_m},
          {"loop_error_after_m", m.loop_error_after_m},
          {"loop_error_before_max_m", m.loop_error_before_max_m},
          {"loop_error_after_max_m", m.loop_error_after_max_m},
          {"accepted", acc},
          {"rejected", rej}};
}

ordered_json pose_graph_json(const PoseGraphResult& g) {
  return {{"converged", g.converged},
          {"iterations", g.iterations},
          {"initial_cost", g.initial_cost},
          {"final_cost", g.final_cost},
          {"rms_whitened_residual",
           {{"odometry", g.odometry_rms},
            {"loop", g.loop_rms},
            {"floor", g.floor_rms},
            {"gravity", g.gravity_rms},
            {"anchor", g.anchor_rms}}},
          {"message", g.message}};
}

ordered_json stretches_json(const MappingResult& m) {
  ordered_json st = ordered_json::array();
  for (const auto& s : m.stretches) {
    ordered_json axes = ordered_json::array();
    for (auto a : s.axes) axes.push_back(std::string(registration::pose_axis_name(a)));
    st.push_back({{"first_frame", s.first_frame},
                  {"last_frame", s.last_frame},
                  {"t0", s.t0},
                  {"t1", s.t1},
                  {"length_m", s.length_m},
                  {"weak_axes", axes}});
  }
  return st;
}

}  // namespace

std::string build_report_json(const BuildResult& r) {
  const MappingResult& m = r.mapping;
  ordered_json j;
  j["format"] = "adit-build-report";
  j["version"] = 1;
  j["frame"] = "mapping: the first frame's sensor frame (x forward, y left, z up), metres";
  j["frames"] = m.frames.size();
  j["imu"] = r.imu;
  j["time_source"] = r.time_source;
  j["distance_m"] = path_length(m.frames);
  j["acquisition_seconds"] = r.acquisition_seconds;
  j["wall_seconds"] = r.wall_seconds;
  j["wall_over_acquisition"] =
      r.acquisition_seconds > 0 ? r.wall_seconds / r.acquisition_seconds : 0.0;
  j["odometry_seconds"] = m.odometry_seconds;
  j["backend_seconds"] = m.backend_seconds;
  j["read_seconds"] = r.read_seconds;
  j["map_points"] = r.map.size();
  j["map"] = {{"voxels", m.map.voxels},
              {"single_view_removed", m.map.single_view_removed},
              {"isolated_removed", m.map.isolated_removed}};
  j["keyframe_count"] = m.keyframes.size();
  j["floor_planes"] = m.floors_found;
  j["floor_constraints"] = m.floor_constraints;
  j["gravity_priors"] = m.gravity_priors;
  j["survey_anchors"] = m.anchors;
  j["loop_closures"] = loops_json(m);
  j["pose_graph"] = pose_graph_json(m.graph);
  j["degenerate_stretches"] = stretches_json(m);
  j["keyframes"] = keyframes_json(m);
  return j.dump(2);
}

void write_build(const fs::path& out_dir, const BuildResult& r, const BuildConfig& config) {
  const auto fmt = io::parse_format(config.cloud_format);
  if (!fmt) throw std::invalid_argument("build: unknown cloud format " + config.cloud_format);
  fs::create_directories(out_dir);
  io::write_cloud(out_dir / ("map." + config.cloud_format), r.map, *fmt);
  io::write_tum(out_dir / "trajectory.tum", r.mapping.trajectory);
  io::write_tum(out_dir / "odometry_trajectory.tum", r.mapping.odometry_trajectory);
  io::write_atomically(out_dir / "report.json",
                       [&](std::ostream& out) { out << build_report_json(r) << '\n'; });
}

}  // namespace adit::slam
