#include "refinement.hpp"

#include <algorithm>

#include "adit/localize/verification.hpp"
#include "adit/registration/parallel.hpp"

namespace adit::localize::detail {

namespace {

using registration::Points;

// Start poses for the slide probe: the best pose shifted by +-d along each weak direction
// of its fit that is mostly a translation (target axes).
std::vector<Eigen::Isometry3d> slide_starts(const Eigen::Isometry3d& T_best,
                                            const registration::Information& info,
                                            const std::vector<double>& distances) {
  std::vector<Eigen::Isometry3d> out;
  for (int i : info.weak_directions) {
    const Eigen::Vector3d u = info.eigenvectors.col(i).head<3>();
    if (u.norm() < 0.7) continue;  // a rotation: no slide to probe
    for (double d : distances)
      for (double sign : {1.0, -1.0}) {
        Eigen::Isometry3d T = T_best;
        T.translation() += sign * d * u.normalized();
        out.push_back(T);
      }
  }
  return out;
}

bool is_duplicate(const std::vector<Refined>& done, const Eigen::Isometry3d& T,
                  const LocalizerConfig& cfg) {
  return std::any_of(done.begin(), done.end(),
                     [&](const Refined& o) { return same_pose(o.icp.T_target_source, T, cfg); });
}

// Whether a candidate whose coarse score is `coarse` can still decide the verdict, given the
// best fine score so far that passes it (`passing`, 0: none): as a fit that passes, or as a
// rival of one. A coarse score bounds the fine one when its band is at least as wide.
bool may_decide(double coarse, double passing, const LocalizerConfig& cfg) {
  if (!cfg.fine_only_deciders || cfg.verification.distance > cfg.coarse_verification.distance)
    return true;
  const VerdictConfig& v = cfg.verdict;
  const double rival =
      std::min({v.ambiguity_ratio, v.ambiguity_ratio_weak, v.ambiguity_ratio_drift});
  return coarse >= v.min_score || (passing > 0 && coarse >= rival * passing);
}

bool by_score(const Refined& a, const Refined& b) {
  return a.h.score > b.h.score;
}

registration::IcpConfig fine_icp_config(const LocalizerConfig& cfg) {
  registration::IcpConfig ic = cfg.icp;
  ic.max_correspondence_distance = cfg.icp_fine_distance;
  return ic;
}

// Fine ICP in least squares, whose basin draws nearby starts to one pose, then polished from
// there with the robust kernel, which discounts what the map does not explain (dust).
registration::IcpResult fine_icp(const PreparedScan& q, const MapSurface& map,
                                 const Eigen::Isometry3d& T0, const LocalizerConfig& cfg) {
  const registration::IcpConfig ic = fine_icp_config(cfg);
  auto r = registration::align_icp(q.fine_icp, map.index, map.normals, T0, ic);
  if (cfg.icp_fine_kernel == registration::RobustKernel::none) return r;
  registration::IcpConfig polish = ic;
  polish.kernel = cfg.icp_fine_kernel;
  polish.kernel_scale = cfg.icp_fine_kernel_scale;
  return registration::align_icp(q.fine_icp, map.index, map.normals, r.T_target_source, polish);
}

Verification verify(const Points& pts, const registration::Normals& nrm, const PreparedScan& q,
                    const Refined& x, const MapSurface& map, const VerificationConfig& vc) {
  return verify_hypothesis(pts, nrm, q.origins, x.icp.T_target_source, map.index, map.normals,
                           map.occupancy, vc);
}

void verify_fine(Refined& x, const PreparedScan& q, const MapSurface& map,
                 const LocalizerConfig& cfg) {
  const Verification v = verify(q.fine, q.fine_normals, q, x, map, cfg.verification);
  x.h.T_map_scan = x.icp.T_target_source;
  x.h.score = v.score;
  x.h.fitness = v.support;
  x.h.inlier_rmse_m = v.rmse;
  x.h.inliers = v.supported;
  x.h.free_space_violation = v.violation;
  x.h.residual_sigma_m = v.residual_sigma;
}

// The best pose's information and residual over the whole fine cloud, not the subset (once
// per candidate).
void full_information(Refined& x, const PreparedScan& q, const MapSurface& map,
                      const LocalizerConfig& cfg) {
  if (x.whole_cloud || q.fine_icp.size() >= q.fine.size()) return;
  x.whole_cloud = true;
  registration::IcpConfig evaluate_only = fine_icp_config(cfg);
  evaluate_only.max_iterations = 0;
  const auto full =
      registration::align_icp(q.fine, map.index, map.normals, x.icp.T_target_source, evaluate_only);
  x.icp.information = full.information;
  x.icp.inlier_rmse = full.inlier_rmse;
}

// Coarse ICP on every hypothesis (one per thread, each ICP single-threaded, merged in the
// hypotheses' order), scored cheaply on the coarse cloud, best first.
std::vector<Refined> coarse_candidates(const PreparedScan& q,
                                       const std::vector<registration::RansacCandidate>& hypotheses,
                                       const MapSurface& map, const LocalizerConfig& cfg) {
  registration::IcpConfig ic = cfg.icp;
  ic.max_correspondence_distance = cfg.icp_coarse_distance;
  ic.max_iterations = cfg.icp_coarse_iterations;
  ic.kernel = cfg.icp_coarse_kernel;
  ic.kernel_scale = cfg.icp_coarse_kernel_cells * cfg.coarse.voxel_size;
  const int threads = std::max(1, ic.num_threads);
  ic.num_threads = 1;
  std::vector<Refined> coarse(hypotheses.size());
  registration::detail::parallel_chunks(static_cast<int>(coarse.size()), threads, [&](int i) {
    coarse[static_cast<std::size_t>(i)].icp =
        registration::align_icp(q.coarse_icp, map.index, map.normals,
                                hypotheses[static_cast<std::size_t>(i)].T_target_source, ic);
  });
  std::vector<Refined> candidates;
  for (auto& x : coarse) {
    if (is_duplicate(candidates, x.icp.T_target_source, cfg)) continue;
    candidates.push_back(std::move(x));
  }
  VerificationConfig one_thread = cfg.coarse_verification;  // candidates are the parallel part
  one_thread.num_threads = 1;
  registration::detail::parallel_chunks(static_cast<int>(candidates.size()), threads, [&](int i) {
    Refined& x = candidates[static_cast<std::size_t>(i)];
    x.h.score = verify(q.coarse, q.coarse_normals, q, x, map, one_thread).score;
  });
  std::stable_sort(candidates.begin(), candidates.end(), by_score);
  return candidates;
}

}  // namespace

// A few fine ICP iterations tell whether a start returns to a candidate's pose (held there);
// one that does not is a competitor, refined and verified as one.
void probe_near(std::vector<Refined>& candidates, const std::vector<Eigen::Isometry3d>& starts,
                const PreparedScan& q, const MapSurface& map, const LocalizerConfig& cfg) {
  registration::IcpConfig probe = fine_icp_config(cfg);
  probe.max_iterations = cfg.icp_coarse_iterations;
  for (const auto& T0 : starts) {
    Refined x;
    x.icp = registration::align_icp(q.fine_icp, map.index, map.normals, T0, probe);
    if (is_duplicate(candidates, x.icp.T_target_source, cfg)) continue;  // pulled back: held
    x.icp = fine_icp(q, map, x.icp.T_target_source, cfg);
    if (is_duplicate(candidates, x.icp.T_target_source, cfg)) continue;
    verify_fine(x, q, map, cfg);
    candidates.push_back(std::move(x));
  }
  std::stable_sort(candidates.begin(), candidates.end(), by_score);
  if (!candidates.empty()) full_information(candidates.front(), q, map, cfg);
}

bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const LocalizerConfig& c) {
  const double dt = (a.translation() - b.translation()).norm();
  const double dr = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
  return dt < c.merge_translation && dr < c.merge_rotation_deg;
}

Refinement refine(const PreparedScan& q,
                  const std::vector<registration::RansacCandidate>& hypotheses,
                  const MapSurface& map, const LocalizerConfig& cfg, const RefineHooks& hooks,
                  const Found& found) {
  Refinement out;
  const std::vector<Refined> candidates = coarse_candidates(q, hypotheses, map, cfg);
  hooks.stage("icp_coarse");
  if (hooks.out_of_time()) {
    out.timed_out = true;
    return out;
  }

  // Fine ICP and the full verification only for the best few, and after the first only for
  // those that can still decide the verdict.
  std::vector<Refined>& refined = out.candidates;
  const double coarse_best = candidates.empty() ? 0.0 : candidates.front().h.score;
  double passing = found.passing_best;
  for (const auto& c : candidates) {
    if (static_cast<int>(refined.size()) >= cfg.max_fine_hypotheses) break;
    if (c.h.score < cfg.fine_score_ratio * coarse_best) break;
    if (!refined.empty() && !may_decide(c.h.score, passing, cfg)) break;  // nor will the rest
    if (std::any_of(found.poses.begin(), found.poses.end(), [&](const Eigen::Isometry3d& T) {
          return same_pose(T, c.icp.T_target_source, cfg);
        }))
      continue;
    Refined x;
    x.icp = fine_icp(q, map, c.icp.T_target_source, cfg);
    if (is_duplicate(refined, x.icp.T_target_source, cfg)) continue;
    verify_fine(x, q, map, cfg);
    if (x.h.score >= cfg.verdict.min_score) passing = std::max(passing, x.h.score);
    refined.push_back(std::move(x));
    if (hooks.out_of_time()) break;
  }
  hooks.stage("icp_fine");
  std::stable_sort(refined.begin(), refined.end(), by_score);
  if (!refined.empty()) full_information(refined.front(), q, map, cfg);

  // A best fit weak along the drift may have a slid competitor no hypothesis proposed (its
  // ICP counts as verification).
  if (!refined.empty() && !hooks.out_of_time()) {
    const auto starts = slide_starts(refined.front().icp.T_target_source,
                                     refined.front().icp.information, cfg.slide_probe_m);
    probe_near(refined, starts, q, map, cfg);
  }
  hooks.stage("verification");
  return out;
}

void rescore(std::vector<Refined>& candidates, const PreparedScan& q, const MapSurface& map,
             const LocalizerConfig& cfg) {
  for (auto& x : candidates) verify_fine(x, q, map, cfg);
  std::stable_sort(candidates.begin(), candidates.end(), by_score);
}

void merge(std::vector<Refined>& into, std::vector<Refined> more, const PreparedScan& q,
           const MapSurface& map, const LocalizerConfig& cfg) {
  for (auto& x : more)
    if (!is_duplicate(into, x.icp.T_target_source, cfg)) into.push_back(std::move(x));
  std::stable_sort(into.begin(), into.end(), by_score);
  if (!into.empty()) full_information(into.front(), q, map, cfg);
}

}  // namespace adit::localize::detail
