#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "adit/registration/point_index.hpp"
#include "adit/slam/mapping.hpp"
#include "slam_fixtures.hpp"

namespace adit::slam {
namespace {

// The floor line `offset` m to the left of the drift's centreline, from arc length a to b.
std::vector<Eigen::Vector3d> side_path(const std::vector<Eigen::Vector3d>& line, double a, double b,
                                       double offset) {
  std::vector<Eigen::Vector3d> centre, out;
  testing::append_range(centre, line, a, b);
  for (std::size_t i = 0; i + 1 < centre.size(); ++i) {
    const Eigen::Vector3d d = (centre[i + 1] - centre[i]).normalized();
    out.push_back(centre[i] + offset * Eigen::Vector3d(-d.y(), d.x(), 0));
  }
  return out;
}

// Moving objects in a mapping run: the map assembly drops voxels seen by fewer than two
// keyframes (map_assembly.hpp). A walking person is in a 0.1 m voxel for a fraction of a
// second, the rock for as long as it is in range.

// A mapping run along regular_drift from 10 to 50 m with three people on the drift: one
// walking ahead the same way, one coming the other way, one pacing 6 m back and forth.
struct MoversRun {
  std::unique_ptr<testing::SimRun> run;
  std::vector<sim::MovingObject> movers;
  MappingResult mapped;
};

const MoversRun& movers_run() {
  static const MoversRun m = [] {
    MoversRun out;
    const sim::MineLayout layout = testing::first_drift("regular_drift", 7);
    const auto& line = layout.drifts[0].centerline;
    sim::MovingObject ahead, coming, pacing;
    ahead.path = side_path(line, 20, 50, 1.0);
    ahead.speed_mps = 1.3;
    coming.path = side_path(line, 20, 50, -1.0);
    coming.speed_mps = 1.1;
    coming.phase_s = 30.0 / 1.1;  // starts at the far end, walking back
    pacing.path = side_path(line, 32, 38, 0.8);
    pacing.speed_mps = 0.5;
    out.movers = {ahead, coming, pacing};
    testing::RunOptions o;
    o.movers = out.movers;
    std::vector<Eigen::Vector3d> path;
    testing::append_range(path, line, 10, 50);
    out.run = testing::simulate_run(layout, path, 7, o);
    Mapper mapper({}, out.run->imu);
    for (std::size_t i = 0; i < out.run->frames.size(); ++i)
      mapper.add_frame(out.run->frames[i], out.run->times[i]);
    out.mapped = mapper.finish();
    return out;
  }();
  return m;
}

// Inside some person's body (0.1 m to spare, from 0.3 m above the floor) at some time of
// the run: what the map must not keep. `p` in the map's frame (the first sensor pose).
bool on_a_person(const Eigen::Vector3d& p_map, const MoversRun& m) {
  const Eigen::Vector3d p = m.run->trajectory.at(m.run->times.front()).isometry() * p_map;
  const double t_end = m.run->times.back();
  for (const auto& o : m.movers)
    for (double t = 0; t <= t_end; t += 0.05) {
      const auto at = o.at(t);
      const Eigen::Vector3d d = p - at.floor;
      if (d.z() > 0.3 && d.z() < o.height_m + 0.1 && d.head<2>().norm() < o.radius_m + 0.1)
        return true;
    }
  return false;
}

std::size_t count_on_people(const std::vector<Eigen::Vector3d>& pts, const MoversRun& m) {
  std::size_t n = 0;
  for (const auto& p : pts) n += on_a_person(p, m) ? 1 : 0;
  return n;
}

TEST(MovingObjects, PeopleWhoWalkedThroughTheRunLeaveTheMapAndTheRockStays) {
  const MoversRun& m = movers_run();
  const MappingResult& r = m.mapped;
  ASSERT_GT(r.keyframes.size(), 10u);
  MapAssemblyConfig keep_all;
  keep_all.min_keyframes = 1;
  keep_all.isolated_min_neighbors = 0;
  const AssembledMap raw = assemble_map(r.keyframes, r.optimized_poses, keep_all);
  const std::size_t before = count_on_people(raw.points, m);
  const std::size_t after = count_on_people(r.map.points, m);
  // The rock: raw points off the people that still have a map point within 0.2 m.
  registration::Points map_pts;
  for (const auto& p : r.map.points) map_pts.push_back(p.cast<float>());
  const registration::PointIndex index(map_pts);
  std::size_t rock = 0, covered = 0;
  for (const auto& p : raw.points) {
    if (on_a_person(p, m)) continue;
    ++rock;
    covered += index.nearest(p.cast<float>(), 0.2f).found() ? 1 : 0;
  }
  std::printf("people: %zu points without the filters, %zu in the map; rock covered %zu / %zu\n",
              before, after, covered, rock);
  EXPECT_GT(before, 1000u);
  EXPECT_LT(static_cast<double>(after), 0.1 * static_cast<double>(before));
  // The same rule drops rock seen by one keyframe only (far, sparse returns): on this run
  // 4.0% of the raw rock has no map point within 0.2 m.
  EXPECT_GT(static_cast<double>(covered), 0.95 * static_cast<double>(rock));
}

}  // namespace
}  // namespace adit::slam
