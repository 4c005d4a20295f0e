// Every labelled point of a simulated frame is where its model puts it.

#include <gtest/gtest.h>

#include <cmath>

#include "adit/sim/presets.hpp"
#include "adit/sim/random.hpp"
#include "adit/sim/trajectory.hpp"
#include "sim_fixtures.hpp"

namespace adit::sim {
namespace {

struct Checked {
  std::size_t surface = 0, dust = 0, moving = 0, recast_missed = 0;
};

Checked check_frames(const testing::TestWorld& tw, const World& world, const SensorSpec& s,
                     const SimTrajectory& traj, std::size_t max_frames) {
  Checked c;
  const double tol = 5 * s.range_sigma_m + 2e-3;
  const auto times = frame_times(s, traj);
  const std::size_t stride = std::max<std::size_t>(1, times.size() / max_frames);
  for (std::size_t fi = 0; fi < times.size(); fi += stride) {
    const PointCloud f =
        simulate_frame(world, s, traj, times[fi], FrameEffects{}, stream_seed(5, "t", fi));
    EXPECT_EQ(f.time.size(), f.size());
    EXPECT_EQ(f.ring.size(), f.size());
    EXPECT_EQ(f.classification.size(), f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double t = f.time[i];
      EXPECT_GE(t, times[fi]);
      EXPECT_LT(t, times[fi] + 1.0 / s.frame_rate_hz + 1e-9);
      const Pose p = traj.at(t);
      const Eigen::Vector3d pw = p.orientation * f.points[i].cast<double>() + p.position;
      const Eigen::Vector3d ray = pw - p.position;
      const double range = ray.norm();
      const RayHit h =
          tw.caster->cast(p.position.cast<float>(), ray.normalized().cast<float>(), 0, 1000);
      const auto label = static_cast<PointLabel>(f.classification[i]);
      if (label == PointLabel::rock || label == PointLabel::infrastructure) {
        if (!h.hit) {  // the re-cast ray slipped through a crack between triangles
          ++c.recast_missed;
          continue;
        }
        EXPECT_NEAR(range, h.distance, tol) << "frame " << fi << " point " << i;
        EXPECT_EQ(tw.mine.mesh.labels[h.triangle], label);
        ++c.surface;
      } else if (label == PointLabel::dust) {
        bool inside = false;
        for (const auto& d : world.dust) inside |= (pw - d.centre).norm() <= d.radius_m + tol;
        EXPECT_TRUE(inside) << "dust point outside every dust cloud";
        if (h.hit) {
          EXPECT_LE(range, h.distance + tol);
        }
        ++c.dust;
      } else if (label == PointLabel::moving) {
        double best = 1e9;
        for (const auto& m : world.movers)
          best = std::min(best, std::abs(m.surface_distance(pw, t)));
        EXPECT_LE(best, tol) << "moving point off every moving object";
        ++c.moving;
      } else {
        ADD_FAILURE() << "unexpected label " << int(label);
      }
    }
  }
  return c;
}

TEST(Frames, PointsLieOnTheirModels) {
  const MineLayout layout = make_layout("intersection", 3);
  testing::TestWorld tw(layout, 0.2, 3);
  World world = tw.world;
  const Drift& d = layout.drifts[0];
  std::vector<Eigen::Vector3d> path;
  for (double s = 30; s <= 50; s += 1) path.push_back(point_at(d.centerline, s).position);
  DustCloud dust;
  dust.centre = point_at(d.centerline, 44).position + Eigen::Vector3d(0, 0, 1.8);
  dust.radius_m = 1.5;
  dust.returns_per_m = 0.5;
  world.dust.push_back(dust);
  MovingObject person;
  person.path = {point_at(d.centerline, 60).position + Eigen::Vector3d(0, 1.2, 0),
                 point_at(d.centerline, 35).position + Eigen::Vector3d(0, 1.2, 0)};
  world.movers.push_back(person);
  MovingObject car;
  car.shape = MovingObject::Shape::vehicle;
  car.path = {point_at(d.centerline, 62).position, point_at(d.centerline, 100).position};
  car.speed_mps = 3.0;
  world.movers.push_back(car);
  Checked total;
  for (const std::string name : {"vlp16", "zeb_revo", "ipad"}) {
    const SensorSpec& s = sensor(name);
    MotionConfig m = name == "vlp16" ? vehicle_motion() : walking_motion();
    if (name == "ipad") m.look_sweep_deg = 30;
    const SimTrajectory traj = make_trajectory({path}, m, 0.0, 9);
    const Checked c = check_frames(tw, world, s, traj, name == "ipad" ? 30 : 8);
    EXPECT_GT(c.surface, 1000u) << name;
    EXPECT_LE(c.recast_missed * 1000, c.surface) << name;
    total.dust += c.dust;
    total.moving += c.moving;
  }
  EXPECT_GT(total.dust, 20u);
  EXPECT_GT(total.moving, 20u);
}

TEST(Frames, MotionDistortsRawFrames) {
  // A raw frame from a moving vehicle differs from the same frame deskewed by more than
  // the noise: points are in the sensor frame at their own times.
  const MineLayout layout = testing::straight_drift(80);
  testing::TestWorld tw(layout);
  const SensorSpec& s = sensor("vlp16");
  const SimTrajectory traj = make_trajectory({{{5, 0, 0}, {75, 0, 0}}}, vehicle_motion(), 0.0, 1);
  const auto times = frame_times(s, traj);
  const double t0 = times[times.size() / 2];
  FrameEffects fx;
  fx.noise = false;
  const PointCloud f = simulate_frame(tw.world, s, traj, t0, fx, 1);
  const Eigen::Isometry3d T0inv = traj.at(t0).isometry().inverse();
  double max_shift = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Pose p = traj.at(f.time[i]);
    const Eigen::Vector3d deskewed =
        T0inv * (p.orientation * f.points[i].cast<double>() + p.position);
    max_shift = std::max(max_shift, (deskewed - f.points[i].cast<double>()).norm());
  }
  EXPECT_GT(max_shift, 0.3);  // 5 m/s over a 0.1 s sweep: ~0.5 m
  EXPECT_LT(max_shift, 0.7);
}

TEST(Mesh, IntersectionsAreOpenAndFacesClosed) {
  const MineLayout layout = make_layout("intersection", 3);
  testing::TestWorld tw(layout, 0.2, 3);
  const Drift& main = layout.drifts[0];
  const PathPoint at = point_at(main.centerline, 40);
  const Eigen::Vector3f o = (at.position + Eigen::Vector3d(0, 0, 1.5)).cast<float>();
  const Eigen::Vector3f left(-float(at.tangent.y()), float(at.tangent.x()), 0);
  // Into both cross-cut arms (35 m long each): far hits, not the main drift's wall.
  EXPECT_GT(tw.caster->cast(o, left, 0, 1000).distance, 25.0f);
  EXPECT_GT(tw.caster->cast(o, -left, 0, 1000).distance, 25.0f);
  // Away from the junction the wall is close.
  const PathPoint at2 = point_at(main.centerline, 20);
  const Eigen::Vector3f o2 = (at2.position + Eigen::Vector3d(0, 0, 1.5)).cast<float>();
  const RayHit wall = tw.caster->cast(o2, left, 0, 1000);
  ASSERT_TRUE(wall.hit);
  EXPECT_NEAR(wall.distance, 2.25, 0.9);
  // The whole mine is closed: rays in every direction from inside hit something.
  Random rng(4);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3f d(float(rng.normal()), float(rng.normal()), float(rng.normal()));
    d.normalize();
    hits += tw.caster->cast(o2, d, 0, 1000).hit ? 1 : 0;
  }
  EXPECT_GE(hits, 1990);  // at most slivers at the junction cuts leak
}

}  // namespace
}  // namespace adit::sim
