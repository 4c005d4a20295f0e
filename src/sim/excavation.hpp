#pragma once
// A map that predates new excavation: every dead-end heading of the map advanced by some
// metres after the mapping run. The map keeps the old face (a blasted wall across the
// drift at the cut) and nothing beyond it; sections are taken across the cut, so part of
// each scan is rock the map has never seen.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "adit/sim/layout.hpp"
#include "adit/sim/random.hpp"

namespace adit::sim {

/// The old face of one heading (mine frame).
struct ExcavatedHeading {
  int drift = 0;
  double cut_m = 0;        ///< arc length of the old face along the drift
  double advance_m = 0;    ///< metres dug since the map was made
  Eigen::Vector3d face{};  ///< floor centre of the old face
  Eigen::Vector3d axis{};  ///< horizontal unit tangent, pointing into the new rock
};

/// Headings that can have advanced by `advance_m`: in-map drifts ending in a face, at least
/// `advance_m` + 15 m long, with no drift branching off past the cut. Empty for advance 0.
std::vector<ExcavatedHeading> plan_excavation(const MineLayout& layout, double advance_m);

/// True when `p` (mine frame) lies in rock dug after the map was made: past an old face,
/// inside that heading's tube.
bool excavated_after_map(const MineLayout& layout, const std::vector<ExcavatedHeading>& headings,
                         const Eigen::Vector3d& p);

/// Points on each old face (mine frame): the drift's cross-section at the cut sampled every
/// `spacing` m, with blasted relief along the axis (sigma 0.12 m).
std::vector<Eigen::Vector3d> old_face_points(const MineLayout& layout,
                                             const std::vector<ExcavatedHeading>& headings,
                                             double spacing, Random& rng);

/// Section zones across the old faces: from 15 m before each cut to the new face.
std::vector<Zone> excavation_zones(const MineLayout& layout,
                                   const std::vector<ExcavatedHeading>& headings);

}  // namespace adit::sim
