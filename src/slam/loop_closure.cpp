#include "adit/slam/loop_closure.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unordered_set>

#include "adit/registration/icp.hpp"
#include "adit/registration/normals.hpp"
#include "adit/registration/point_index.hpp"
#include "adit/slam/voxel_hash.hpp"

namespace adit::slam {
std::string loop_reason(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

const char* loop_source_name(LoopSource source) {
  return source == LoopSource::place_recognition ? "place_recognition" : "distance_rule";
}

registration::Points submap(const std::vector<Keyframe>& kfs,
                            const std::vector<Eigen::Isometry3d>& T, std::size_t center,
                            const LoopClosureConfig& c) {
  if (center >= kfs.size() || kfs.size() != T.size())
    throw std::invalid_argument("loop closure: submap of a keyframe that does not exist");
  if (!(c.submap_voxel_m > 0))
    throw std::invalid_argument("loop closure: submap voxel must be > 0");
  std::unordered_set<Eigen::Vector3i, VoxelHash> cells;
  registration::Points out;
  const std::size_t lo = center >= c.submap_keyframes ? center - c.submap_keyframes : 0;
  const std::size_t hi = std::min(kfs.size() - 1, center + c.submap_keyframes);
  const Eigen::Isometry3d T_c_w = T[center].inverse();
  for (std::size_t k = lo; k <= hi; ++k) {
    const Eigen::Isometry3d T_c_k = T_c_w * T[k];
    for (const auto& p : kfs[k].points) {
      const Eigen::Vector3d q = T_c_k * p;
      if (cells.insert((q / c.submap_voxel_m).array().floor().cast<int>()).second)
        out.push_back(q.cast<float>());
    }
  }
  return out;
}

std::vector<LoopCandidate> loop_candidates(const std::vector<Keyframe>& kfs,
                                           const std::vector<Eigen::Isometry3d>& T,
                                           const LoopClosureConfig& c) {
  if (kfs.size() != T.size())
    throw std::invalid_argument("loop closure: one pose per keyframe needed");
  if (c.stride < 1 || !(c.max_distance_m > 0) || !(c.min_path_m > 0))
    throw std::invalid_argument("loop closure: stride, max distance, min path must be > 0");
  std::vector<LoopCandidate> out;
  for (std::size_t j = 0; j < kfs.size(); j += c.stride) {
    LoopCandidate best;
    best.distance_m = c.max_distance_m;
    bool found = false;
    for (std::size_t i = 0; i < j; ++i) {
      const double gap = kfs[j].path_m - kfs[i].path_m;
      if (gap < c.min_path_m) break;  // path length only grows with the index
      const double d = (T[j].translation() - T[i].translation()).norm();
      if (d <= best.distance_m) {
        best = {i, j, gap, d};
        found = true;
      }
    }
    if (found) out.push_back(best);
  }
  return out;
}

LoopResult refine_loop(const registration::Points& target, const registration::Points& source,
                       const LoopCandidate& cand, const Eigen::Isometry3d& T_init,
                       const LoopClosureConfig& c) {
  if (c.icp_distances_m.empty()) throw std::invalid_argument("loop closure: no ICP distances");
  LoopResult r;
  r.candidate = cand;
  if (target.size() < 100 || source.size() < 100) {
    r.reason = "too few points in the submaps";
    return r;
  }
  const auto est = registration::estimate_normals(target, {static_cast<float>(c.normal_radius_m)});
  registration::Points tp;
  registration::Normals tn;
  for (std::size_t i = 0; i < target.size(); ++i)
    if (est.valid[i]) {
      tp.push_back(target[i]);
      tn.push_back(est.normals[i]);
    }
  if (tp.size() < 100) {
    r.reason = "too few target normals";
    return r;
  }
  const registration::PointIndex index(tp);
  Eigen::Isometry3d T_cur = T_init;
  registration::IcpResult icp;
  for (double d : c.icp_distances_m) {
    registration::IcpConfig ic;
    ic.max_correspondence_distance = d;
    ic.num_threads = c.num_threads;
    ic.kernel = registration::RobustKernel::huber;
    ic.kernel_scale = 0.5 * d;
    icp = registration::align_icp(source, index, tn, T_cur, ic);
    T_cur = icp.T_target_source;
  }
  r.T_from_to = T_cur;
  r.fitness = icp.fitness;
  r.rmse_m = icp.inlier_rmse;
  r.correction_m = (T_cur.translation() - T_init.translation()).norm();
  r.min_eigenvalue = icp.information.eigenvalues[0];
  r.degenerate = !icp.information.weak_directions.empty();
  if (r.fitness < c.min_fitness)
    r.reason = loop_reason("fitness %.2f < %.2f", r.fitness, c.min_fitness);
  else if (r.rmse_m > c.max_rmse_m)
    r.reason = loop_reason("rmse %.3f m > %.3f m", r.rmse_m, c.max_rmse_m);
  else if (icp.information.eigenvalues[5] <= 0)
    r.reason = "no information";
  if (!r.reason.empty()) return r;
  const double s2 = std::max(r.rmse_m, 0.01) * std::max(r.rmse_m, 0.01);
  registration::Matrix6d info = icp.information.matrix / s2 * c.information_scale;
  info = 0.5 * (info + info.transpose());
  info += registration::Matrix6d::Identity() * 1e-6 * info.diagonal().maxCoeff();
  r.information = info;
  r.accepted = true;
  return r;
}

LoopResult verify_loop(const std::vector<Keyframe>& kfs, const std::vector<Eigen::Isometry3d>& T,
                       const LoopCandidate& cand, const LoopClosureConfig& c) {
  if (cand.from >= kfs.size() || cand.to >= kfs.size() || kfs.size() != T.size())
    throw std::invalid_argument("loop closure: candidate names a keyframe that does not exist");
  if (c.icp_distances_m.empty()) throw std::invalid_argument("loop closure: no ICP distances");
  LoopResult r = refine_loop(submap(kfs, T, cand.from, c), submap(kfs, T, cand.to, c), cand,
                             T[cand.from].inverse() * T[cand.to], c);
  if (r.accepted && r.correction_m > c.max_correction_m) {
    r.accepted = false;
    r.reason = loop_reason("correction %.2f m > %.2f m", r.correction_m, c.max_correction_m);
    r.information = registration::Matrix6d::Zero();
  }
  return r;
}

}  // namespace adit::slam
