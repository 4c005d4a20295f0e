#include "adit/registration/global_registration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "adit/registration/parallel.hpp"

namespace adit::registration {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// `kept` maps the downsampled points to the raw ones (for per-point viewpoints).
Normals oriented(const Points& points, const Normals& normals, const std::vector<int>& kept,
                 const Viewpoints& views, const InteriorConfig& interior) {
  if (views.positions.empty()) return orient_toward_interior(points, normals, interior);
  if (views.point_viewpoint.empty()) return orient_toward_viewpoints(points, normals, views);
  Viewpoints mapped;
  mapped.positions = views.positions;
  mapped.point_viewpoint.reserve(kept.size());
  for (int i : kept) {
    if (i < 0 || static_cast<std::size_t>(i) >= views.point_viewpoint.size())
      throw std::invalid_argument("prepare_cloud: point_viewpoint does not cover the points");
    mapped.point_viewpoint.push_back(views.point_viewpoint[static_cast<std::size_t>(i)]);
  }
  return orient_toward_viewpoints(points, normals, mapped);
}

// Share of source points whose nearest target point is within `max_d` and whose
// point-to-plane distance to it is below `plane_d`.
double tight_fitness(const Points& source, const PointIndex& target, const Normals& normals,
                     const Eigen::Isometry3d& T, double max_d, double plane_d) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  std::size_t in = 0;
  for (const auto& p : source) {
    const Eigen::Vector3f q = R * p + t;
    const Neighbor nb = target.nearest(q, static_cast<float>(max_d));
    if (!nb.found()) continue;
    const auto j = static_cast<std::size_t>(nb.index);
    in += std::abs(normals[j].dot(q - target.points()[j])) < plane_d;
  }
  return static_cast<double>(in) / static_cast<double>(source.size());
}

}  // namespace

PreparedCloud prepare_cloud(const Points& points, const Viewpoints& viewpoints,
                            bool build_feature_index, const GlobalRegistrationConfig& config) {
  if (points.empty()) throw std::invalid_argument("prepare_cloud: cloud is empty");
  PreparedCloud out;
  const auto t_all = Clock::now();

  auto t0 = Clock::now();
  const DownsampleResult feat = downsample(points, config.feature_downsample);
  const DownsampleResult fine = downsample(points, config.icp_downsample);
  out.times.downsample = seconds_since(t0);
  if (feat.points.size() < 3 || fine.points.size() < 3)
    throw std::invalid_argument("prepare_cloud: fewer than 3 points left after downsampling");

  t0 = Clock::now();
  out.feature_points = feat.points;
  const NormalEstimate fn = estimate_normals(out.feature_points, config.feature_normals);
  out.feature_normals =
      oriented(out.feature_points, fn.normals, feat.indices, viewpoints, config.interior);
  const NormalEstimate in = estimate_normals(fine.points, config.icp_normals);
  const Normals icp_n =
      oriented(fine.points, in.normals, fine.indices, viewpoints, config.interior);
  for (std::size_t i = 0; i < fine.points.size(); ++i) {
    if (!in.valid[i] || !icp_n[i].allFinite()) continue;
    out.icp_points.push_back(fine.points[i]);
    out.icp_normals.push_back(icp_n[i]);
  }
  out.times.normals = seconds_since(t0);
  if (out.icp_points.size() < 3)
    throw std::invalid_argument("prepare_cloud: fewer than 3 points with valid normals");

  t0 = Clock::now();
  FpfhConfig fc = config.fpfh;
  fc.num_threads = std::max(fc.num_threads, config.num_threads);
  out.fpfh = compute_fpfh(out.feature_points, out.feature_normals, fc);
  out.times.fpfh = seconds_since(t0);

  t0 = Clock::now();
  out.feature_point_index = std::make_unique<PointIndex>(out.feature_points);
  out.icp_point_index = std::make_unique<PointIndex>(out.icp_points);
  if (build_feature_index)
    out.feature_index =
        std::make_unique<FeatureIndex>(out.fpfh.features, out.fpfh.valid, config.feature_index);
  out.times.feature_index = seconds_since(t0);
  out.times.total = seconds_since(t_all);
  return out;
}

GlobalRegistrationResult register_prepared(const PreparedCloud& source, const PreparedCloud& target,
                                           const GlobalRegistrationConfig& config) {
  if (!target.feature_index || !target.feature_point_index || !target.icp_point_index)
    throw std::invalid_argument("register_prepared: target was prepared without its indices");
  GlobalRegistrationResult out;
  const auto t_all = Clock::now();

  auto t0 = Clock::now();
  MatchConfig mc = config.match;
  mc.num_threads = std::max(mc.num_threads, config.num_threads);
  const Correspondences corr =
      target.feature_index->match(source.fpfh.features, source.fpfh.valid, mc);
  out.correspondences = corr.size();
  out.times.matching = seconds_since(t0);

  t0 = Clock::now();
  RansacConfig rc = config.ransac;
  rc.num_threads = std::max(rc.num_threads, config.num_threads);
  const RansacResult rr = ransac(source.feature_points, *target.feature_point_index, corr, rc);
  out.ransac = rr.stats;
  out.times.ransac = seconds_since(t0);

  // Screening: a short ICP on the feature-scale points from every hypothesis (one per
  // thread), then the distinct results ranked by support at the feature scale.
  t0 = Clock::now();
  std::vector<RegistrationCandidate> screened(rr.hypotheses.size());
  detail::parallel_chunks(static_cast<int>(screened.size()), config.num_threads, [&](int i) {
    RegistrationCandidate& c = screened[static_cast<std::size_t>(i)];
    c.coarse = rr.hypotheses[static_cast<std::size_t>(i)];
    IcpConfig sc = config.icp;
    sc.num_threads = 1;
    sc.max_iterations = config.screen_iterations;
    sc.max_correspondence_distance = config.screen_distance;
    Eigen::Isometry3d T = align_icp(source.feature_points, *target.feature_point_index,
                                    target.feature_normals, c.coarse.T_target_source, sc)
                              .T_target_source;
    sc.max_correspondence_distance = config.screen_fine_distance;
    c.screened =
        align_icp(source.feature_points, *target.feature_point_index, target.feature_normals, T, sc)
            .T_target_source;
    c.screen_support =
        tight_fitness(source.feature_points, *target.feature_point_index, target.feature_normals,
                      c.screened, config.screen_fine_distance, config.screen_plane_distance);
  });
  std::stable_sort(screened.begin(), screened.end(), [](const auto& a, const auto& b) {
    return a.screen_support > b.screen_support;
  });
  std::vector<RegistrationCandidate> chosen;
  for (auto& c : screened) {
    if (static_cast<int>(chosen.size()) >= config.refine_hypotheses) break;
    const bool dup = std::any_of(chosen.begin(), chosen.end(), [&](const auto& u) {
      return !distinct(u.screened, c.screened, rc);
    });
    if (!dup) chosen.push_back(std::move(c));
  }
  out.times.screening = seconds_since(t0);

  t0 = Clock::now();
  IcpConfig ic = config.icp;
  ic.num_threads = std::max(ic.num_threads, config.num_threads);
  for (auto& c : chosen) {
    c.refined =
        align_icp(source.icp_points, *target.icp_point_index, target.icp_normals, c.screened, ic);
    c.tight_fitness = tight_fitness(source.icp_points, *target.icp_point_index, target.icp_normals,
                                    c.refined.T_target_source, ic.max_correspondence_distance,
                                    config.score_plane_distance);
    out.candidates.push_back(std::move(c));
  }
  std::stable_sort(out.candidates.begin(), out.candidates.end(), [](const auto& a, const auto& b) {
    if (a.tight_fitness != b.tight_fitness) return a.tight_fitness > b.tight_fitness;
    return a.refined.inlier_rmse < b.refined.inlier_rmse;
  });
  // Hypotheses that ICP took to the same pose count once.
  std::vector<RegistrationCandidate> unique;
  for (auto& c : out.candidates) {
    const bool dup = std::any_of(unique.begin(), unique.end(), [&](const auto& u) {
      return !distinct(u.refined.T_target_source, c.refined.T_target_source, rc);
    });
    if (!dup) unique.push_back(std::move(c));
  }
  out.candidates = std::move(unique);
  if (!out.candidates.empty() && config.polish_kernel_scale > 0.0) {
    IcpConfig pc = ic;
    pc.kernel = RobustKernel::cauchy;
    pc.kernel_scale = config.polish_kernel_scale;
    pc.max_iterations = config.polish_iterations;
    RegistrationCandidate& best = out.candidates.front();
    best.refined = align_icp(source.icp_points, *target.icp_point_index, target.icp_normals,
                             best.refined.T_target_source, pc);
  }
  if (out.candidates.size() > 1 && out.candidates[0].tight_fitness > 0)
    out.ambiguity_ratio = out.candidates[1].tight_fitness / out.candidates[0].tight_fitness;
  out.times.icp = seconds_since(t0);
  out.times.total = seconds_since(t_all);
  return out;
}

GlobalRegistrationResult register_global(const Points& source, const Viewpoints& source_views,
                                         const Points& target, const Viewpoints& target_views,
                                         const GlobalRegistrationConfig& config) {
  const auto t_all = Clock::now();
  const PreparedCloud t = prepare_cloud(target, target_views, true, config);
  const PreparedCloud s = prepare_cloud(source, source_views, false, config);
  GlobalRegistrationResult out = register_prepared(s, t, config);
  out.times.downsample = s.times.downsample + t.times.downsample;
  out.times.normals = s.times.normals + t.times.normals;
  out.times.fpfh = s.times.fpfh + t.times.fpfh;
  out.times.feature_index = s.times.feature_index + t.times.feature_index;
  out.times.total = seconds_since(t_all);
  return out;
}

}  // namespace adit::registration
