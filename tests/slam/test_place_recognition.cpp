#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "adit/slam/keyframes.hpp"
#include "adit/slam/loop_closure.hpp"
#include "adit/slam/mapping.hpp"
#include "adit/slam/metrics.hpp"
#include "adit/slam/place_recognition.hpp"
#include "slam_fixtures.hpp"

namespace adit::slam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Keyframes of a simulated run at the true poses: every point moved into its frame's
// sensor pose by the exact trajectory at the point's time (ideal deskewing).
struct TruthKeyframes {
  std::unique_ptr<testing::SimRun> run;
  std::vector<Keyframe> keyframes;
  std::vector<Eigen::Isometry3d> T;  ///< true keyframe poses
};

std::unique_ptr<TruthKeyframes> truth_keyframes(std::unique_ptr<testing::SimRun> run) {
  auto out = std::make_unique<TruthKeyframes>();
  KeyframeBuilder kb;
  for (std::size_t i = 0; i < run->frames.size(); ++i) {
    const PointCloud& f = run->frames[i];
    const Eigen::Isometry3d T0 = interpolate(run->truth, run->times[i]);
    const Eigen::Isometry3d T0_inv = T0.inverse();
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(f.size());
    double last_t = -1e300;
    Eigen::Isometry3d T_0_p = Eigen::Isometry3d::Identity();
    for (std::size_t j = 0; j < f.size(); ++j) {
      if (f.time[j] != last_t) {
        last_t = f.time[j];
        T_0_p = T0_inv * interpolate(run->truth, last_t);
      }
      pts.push_back(T_0_p * f.points[j].cast<double>());
    }
    kb.add(T0, run->times[i], pts, T0, {});
  }
  out->keyframes = kb.take();
  for (const auto& k : out->keyframes) out->T.push_back(k.T_odom_sensor);
  out->run = std::move(run);
  return out;
}

// The loop of test_mapping (drift A 60 m, B's legs 20 m, 8 m bends, 20 m side): the route
// starts and ends in drift A near x = 3 m, ~130 m apart along the path.
const TruthKeyframes& loop_keyframes() {
  static const auto kf = [] {
    const testing::LoopRoute r = testing::loop_route(60, 20, 8, 20);
    return truth_keyframes(testing::simulate_run(r.layout, r.path, 5, {.mesh_resolution_m = 0.25}));
  }();
  return *kf;
}

// A straight featureless drift, 5 to 70 m: every place looks like every other.
const TruthKeyframes& straight_keyframes() {
  static const auto kf = [] {
    return truth_keyframes(testing::simulate_run("straight_featureless", 5, 70, 3));
  }();
  return *kf;
}

double angle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

// The far half of the run drifted 20 m and 10 deg: the distance rule sees no loop; place
// recognition finds it and measures the true relative pose.
TEST(PlaceRecognition, FindsALoopBeyondTheDistanceRule) {
  const TruthKeyframes& t = loop_keyframes();
  const std::size_t n = t.keyframes.size();
  ASSERT_GT(n, 30u);
  EXPECT_FALSE(loop_candidates(t.keyframes, t.T).empty());  // at the truth it would
  Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();
  drift.translation() = Eigen::Vector3d(14, 14, 1.0);  // ~20 m
  drift.linear() = Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d pivot = t.T[n / 2];
  std::vector<Eigen::Isometry3d> est = t.T;
  for (std::size_t k = n / 2; k < n; ++k) est[k] = pivot * drift * pivot.inverse() * t.T[k];
  EXPECT_TRUE(loop_candidates(t.keyframes, est).empty());
  const LoopClosureConfig loops;
  const PlaceRecognitionConfig config;
  const PlaceDescriptors places = describe_places(t.keyframes, est, loops, config);
  EXPECT_GT(places.keyframes.size(), n / 3);
  const auto cands = place_candidates(t.keyframes, est, places, {}, config);
  ASSERT_FALSE(cands.empty());
  std::size_t accepted = 0, true_pairs = 0;
  for (const auto& c : cands) {
    EXPECT_EQ(c.source, LoopSource::place_recognition);
    EXPECT_GE(c.path_gap_m, config.min_path_m);
    const LoopResult r = verify_place(places, est, c, loops, config);
    const Eigen::Isometry3d truth = t.T[c.from].inverse() * t.T[c.to];
    const bool overlap = truth.translation().norm() < 8.0;
    true_pairs += overlap ? 1 : 0;
    std::printf(
        "  %zu-%zu descriptor %.3f true distance %.1f m: %s fitness %.2f rmse %.3f "
        "ambiguity %.2f eig %.4f error %.3f m %.2f deg\n",
        c.from, c.to, c.descriptor_distance, truth.translation().norm(),
        r.accepted ? "accepted" : r.reason.c_str(), r.fitness, r.rmse_m, r.ambiguity_ratio,
        r.min_eigenvalue, (r.T_from_to.translation() - truth.translation()).norm(),
        angle(r.T_from_to, truth) / kDeg);
    if (!r.accepted) {
      EXPECT_FALSE(r.reason.empty());
      continue;
    }
    ++accepted;
    EXPECT_EQ(r.candidate.source, LoopSource::place_recognition);
    // Every accepted loop is a true one, at the true relative pose.
    EXPECT_LT((r.T_from_to.translation() - truth.translation()).norm(), 0.05)
        << c.from << "-" << c.to;
    EXPECT_LT(angle(r.T_from_to, truth), 0.3 * kDeg) << c.from << "-" << c.to;
    EXPECT_GT(r.information.diagonal().minCoeff(), 0.0);
  }
  EXPECT_GT(true_pairs, 0u);
  EXPECT_GE(accepted, 1u);
}

// Two places ~40 m apart in a straight featureless drift look alike: the registration slides,
// and the pair is rejected with a reason.
TEST(PlaceRecognition, LookAlikePlacesInAStraightDriftAreRejected) {
  const TruthKeyframes& t = straight_keyframes();
  const PlaceRecognitionConfig config;
  const PlaceDescriptors places = describe_places(t.keyframes, t.T, {}, config);
  ASSERT_GE(places.keyframes.size(), 4u);
  std::size_t tested = 0;
  for (std::size_t a = 0; a < places.keyframes.size(); ++a)
    for (std::size_t b = a + 1; b < places.keyframes.size(); ++b) {
      const std::size_t i = places.keyframes[a], j = places.keyframes[b];
      const double gap = t.keyframes[j].path_m - t.keyframes[i].path_m;
      if (gap < 35 || gap > 45 || tested >= 2) continue;
      // The estimate has drifted so that the two seem to be one place: only the
      // look-alike gates can reject them.
      std::vector<Eigen::Isometry3d> est = t.T;
      est[j] = t.T[i];
      const LoopCandidate c{i, j, gap, 0, LoopSource::place_recognition, 0};
      const LoopResult r = verify_place(places, est, c, {}, config);
      std::printf("  %zu-%zu gap %.1f m: %s fitness %.2f ambiguity %.2f eig %.4f\n", i, j, gap,
                  r.accepted ? "accepted" : r.reason.c_str(), r.fitness, r.ambiguity_ratio,
                  r.min_eigenvalue);
      EXPECT_FALSE(r.accepted);
      EXPECT_TRUE(r.reason.find("ambiguous") != std::string::npos ||
                  r.reason.find("weak direction") != std::string::npos)
          << r.reason;
      ++tested;
    }
  EXPECT_EQ(tested, 2u);
}

// In the mapper: with the distance rule's reach cut to 0.1 m it proposes nothing, and the
// loop is closed by place recognition alone, as robust pose-graph edges like the others.
TEST(PlaceRecognition, MapperClosesTheLoopByPlaceRecognition) {
  const testing::SimRun& run = *loop_keyframes().run;
  MappingConfig config;
  config.loops.max_distance_m = 0.1;
  config.place_recognition = true;
  Mapper mapper(config, run.imu);
  for (std::size_t i = 0; i < run.frames.size(); ++i) mapper.add_frame(run.frames[i], run.times[i]);
  const MappingResult r = mapper.finish();
  std::size_t accepted = 0;
  for (const auto& l : r.loops) {
    EXPECT_EQ(l.candidate.source, LoopSource::place_recognition);
    accepted += l.accepted ? 1 : 0;
  }
  const auto before = trajectory_errors(r.odometry_trajectory, run.truth, {});
  const auto after = trajectory_errors(r.trajectory, run.truth, {});
  std::printf("mapper: %zu/%zu place loops, ATE %.3f -> %.3f m, loop error %.3f -> %.3f m\n",
              accepted, r.loops.size(), before.ate_rmse_m, after.ate_rmse_m, r.loop_error_before_m,
              r.loop_error_after_m);
  EXPECT_GE(accepted, 1u);
  EXPECT_LT(r.loop_error_after_m, 0.02);
  EXPECT_LE(after.ate_rmse_m, 0.2);
  EXPECT_LE(after.final_error_m, 0.1);
}

TEST(PlaceRecognition, BadInputThrows) {
  const TruthKeyframes& t = straight_keyframes();
  const std::vector<Eigen::Isometry3d> fewer(t.T.begin(), t.T.end() - 1);
  EXPECT_THROW(describe_places(t.keyframes, fewer), std::invalid_argument);
  EXPECT_THROW(describe_places({}, {}), std::invalid_argument);
  PlaceRecognitionConfig zero;
  zero.stride = 0;
  EXPECT_THROW(describe_places(t.keyframes, t.T, {}, zero), std::invalid_argument);
  // Keyframes without points are not described; verifying them is an error.
  std::vector<Keyframe> empty(5);
  const std::vector<Eigen::Isometry3d> poses(5, Eigen::Isometry3d::Identity());
  const PlaceDescriptors none = describe_places(empty, poses);
  EXPECT_TRUE(none.keyframes.empty());
  EXPECT_TRUE(place_candidates(empty, poses, none).empty());
  EXPECT_THROW(place_candidates(empty, fewer, none), std::invalid_argument);
  EXPECT_THROW(verify_place(none, poses, {0, 4, 40, 0, LoopSource::place_recognition, 0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace adit::slam
