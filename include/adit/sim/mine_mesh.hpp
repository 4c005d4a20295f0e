#pragma once
// Builds the mine surface: every drift's cross-section swept along its centerline,
// displaced by blasted-rock relief at several scales plus overbreak cavities, dead-end
// faces, openings cut where drifts meet, and the installed infrastructure.

#include <cstdint>

#include "adit/sim/layout.hpp"
#include "adit/sim/mesh.hpp"

namespace adit::sim {

struct ReliefConfig {
  /// Value-noise octaves: wavelength (m) and amplitude (m) along the surface normal.
  double wavelengths_m[4] = {2.0, 0.8, 0.3, 0.1};
  double amplitudes_m[4] = {0.16, 0.07, 0.03, 0.01};
  double floor_factor = 0.25;                ///< floors are smoother (mucked and graded)
  double overbreak_depth_m[2] = {0.3, 0.9};  ///< min, max cavity depth
  double overbreak_radius_m[2] = {0.7, 1.8};
};

struct MeshConfig {
  double resolution_m = 0.15;  ///< target triangle edge along and around the drift
  ReliefConfig relief;
};

struct Mine {
  MineLayout layout;
  TriangleMesh mesh;
};

/// Deterministic for the same layout, config and seed.
Mine build_mine(const MineLayout& layout, const MeshConfig& config, std::uint64_t seed);

/// Whether `p` lies inside drift `d`'s nominal (relief-free) void, shrunk by `margin`.
bool inside_nominal_void(const Drift& d, const Eigen::Vector3d& p, double margin);

}  // namespace adit::sim
