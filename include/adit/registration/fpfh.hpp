#pragma once
// Fast Point Feature Histograms (Rusu et al. 2009): 33 bins, three 11-bin histograms of the
// Darboux-frame angles (pcl::computePairFeatures), each normalised to sum 100. The bins,
// weights and normalisation are PCL's FPFHEstimation's (test_fpfh_pcl.cpp checks that the
// descriptors agree); unlike it, each point's neighbourhood is searched once, not twice.
//
// Neighbourhoods are true radius searches capped at the `max_neighbors` nearest points.
// Points whose normal is invalid (non-finite, or not unit length within 1e-3) take no
// part: they are nobody's neighbour, get an all-zero descriptor and valid[i] == 0, as do
// points with no valid neighbour within the radius. Matching skips invalid descriptors.
// Descriptors depend on the normals' signs: orient the normals first (normals.hpp).

#include <cstdint>
#include <vector>

#include "adit/registration/types.hpp"

namespace adit::registration {

struct FpfhConfig {
  float radius = 2.5f;      ///< m (the paper: 5 x the 0.5 m voxel, normals at 1 m)
  int max_neighbors = 100;  ///< nearest neighbours kept within the radius
  int num_threads = 2;      ///< >= 1; the result does not depend on it
  /// The neighbour lists found for the first pass are kept for the second up to this many
  /// entries in all (8 bytes each); a larger cloud (a map build) is searched twice.
  std::size_t max_cached_neighbors = 20'000'000;
};

struct FpfhResult {
  Features features;                ///< one 33-bin column per input point
  std::vector<std::uint8_t> valid;  ///< 1 = valid descriptor, 0 = zero descriptor
  int num_invalid = 0;
};

/// Throws std::invalid_argument on non-finite points, a size mismatch or a bad config.
FpfhResult compute_fpfh(const Points& points, const Normals& normals,
                        const FpfhConfig& config = {});

}  // namespace adit::registration
