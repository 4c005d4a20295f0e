#pragma once
// From the scan's descriptors to coarse pose hypotheses (private to the Localizer):
// correspondences in FPFH space restricted to the prior region, RANSAC, and a second RANSAC
// away from the first's best place, so that a look-alike competitor reaches the verdict.

#include <cstdint>
#include <vector>

#include "adit/localize/localizer_config.hpp"
#include "adit/registration/ransac.hpp"
#include "map_region.hpp"
#include "scan_preparation.hpp"

namespace adit::localize::detail {

/// The valid descriptors to match: all, or when there are more than `cap`, every k-th of them
/// in the coarse cloud's cell order (so the subset stays spread over the scan).
std::vector<std::uint8_t> matched_subset(const std::vector<std::uint8_t>& valid, int cap);

/// Correspondences of the scan's (subset of) descriptors with the map's, inside `region`.
registration::Correspondences match_features(const registration::FeatureIndex& map_features,
                                             const registration::Points& map_points,
                                             const PreparedScan& q, const MapRegion& region,
                                             const LocalizerConfig& cfg,
                                             const registration::MatchConfig& with);

/// RANSAC's distinct hypotheses, and those of the search elsewhere (cfg.search_elsewhere).
std::vector<registration::RansacCandidate> search_poses(
    const PreparedScan& q, const registration::PointIndex& map,
    const registration::Correspondences& matches, const registration::RansacConfig& with,
    const LocalizerConfig& cfg);

}  // namespace adit::localize::detail
