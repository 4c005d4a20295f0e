#include "pose_search.hpp"

#include <algorithm>

namespace adit::localize::detail {
namespace {

// A look-alike place (a twin drift) may collect too few correspondences to survive beside
// the best one: a second RANSAC among the matches away from where `T_best` puts the scan,
// so that a competitor, if there is one, reaches the verdict.
std::vector<registration::RansacCandidate> search_elsewhere(
    const PreparedScan& q, const registration::PointIndex& map,
    const registration::Correspondences& matches, const Eigen::Isometry3d& T_best,
    const registration::RansacConfig& rc, const LocalizerConfig& cfg) {
  const Eigen::Vector3d centre = T_best * q.centroid;
  const double r = q.radius + cfg.elsewhere_margin;
  registration::Correspondences elsewhere;
  for (const auto& c : matches)
    if ((map.points()[static_cast<std::size_t>(c.target)].cast<double>() - centre).squaredNorm() >
        r * r)
      elsewhere.push_back(c);
  registration::RansacConfig rc2 = rc;
  rc2.seed = rc.seed ^ 0x9e3779b97f4a7c15ull;
  rc2.num_hypotheses = cfg.elsewhere_hypotheses;
  rc2.min_iterations = static_cast<int>(rc.min_iterations * cfg.elsewhere_share);
  rc2.max_validations = std::max(1, static_cast<int>(rc.max_validations * cfg.elsewhere_share));
  return registration::ransac(q.coarse, map, elsewhere, rc2).hypotheses;
}

}  // namespace

std::vector<std::uint8_t> matched_subset(const std::vector<std::uint8_t>& valid, int cap) {
  const auto n = std::count(valid.begin(), valid.end(), std::uint8_t{1});
  if (cap <= 0 || n <= cap) return valid;
  std::vector<std::uint8_t> keep(valid.size(), 0);
  const double step = static_cast<double>(n) / cap;
  double next = 0;
  int seen = 0;
  for (std::size_t i = 0; i < valid.size(); ++i) {
    if (!valid[i]) continue;
    if (seen++ >= next) {
      keep[i] = 1;
      next += step;
    }
  }
  return keep;
}

registration::Correspondences match_features(const registration::FeatureIndex& map_features,
                                             const registration::Points& map_points,
                                             const PreparedScan& q, const MapRegion& region,
                                             const LocalizerConfig& cfg,
                                             const registration::MatchConfig& with) {
  registration::Correspondences m = map_features.match(
      q.features.features, matched_subset(q.features.valid, cfg.max_matched_features), with);
  if (region.restricted)
    std::erase_if(m, [&](const registration::Correspondence& c) {
      return !region.contains(map_points[static_cast<std::size_t>(c.target)]);
    });
  return m;
}

std::vector<registration::RansacCandidate> search_poses(
    const PreparedScan& q, const registration::PointIndex& map,
    const registration::Correspondences& matches, const registration::RansacConfig& with,
    const LocalizerConfig& cfg) {
  auto coarse = registration::ransac(q.coarse, map, matches, with);
  if (cfg.search_elsewhere && !coarse.hypotheses.empty()) {
    const auto more =
        search_elsewhere(q, map, matches, coarse.hypotheses.front().T_target_source, with, cfg);
    coarse.hypotheses.insert(coarse.hypotheses.end(), more.begin(), more.end());
  }
  return std::move(coarse.hypotheses);
}

}  // namespace adit::localize::detail
