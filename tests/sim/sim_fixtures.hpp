#pragma once
// Shared helpers for the simulator tests: a small straight capped drift, a world.

#include <memory>

#include "adit/sim/layout.hpp"
#include "adit/sim/mine_mesh.hpp"
#include "adit/sim/raycaster.hpp"
#include "adit/sim/scan.hpp"

namespace adit::sim::testing {

/// A single straight 4.5 m x 4.5 m drift of `length` m along +x from the origin, capped.
inline MineLayout straight_drift(double length) {
  MineLayout m;
  m.preset = "test_straight";
  Drift d;
  d.name = "test";
  d.centerline = {{0, 0, 0}};
  append_line(d.centerline, {length, 0, 0});
  d.infra.pipes = true;
  m.drifts.push_back(d);
  m.zones.push_back({0, 2, length - 2, SectionType::regular_drift});
  return m;
}

struct TestWorld {
  Mine mine;
  std::unique_ptr<RayCaster> caster;
  World world;
  explicit TestWorld(const MineLayout& layout, double resolution = 0.2, std::uint64_t seed = 7) {
    MeshConfig c;
    c.resolution_m = resolution;
    mine = build_mine(layout, c, seed);
    caster = std::make_unique<RayCaster>(mine.mesh);
    world.mesh = &mine.mesh;
    world.caster = caster.get();
  }
};

}  // namespace adit::sim::testing
