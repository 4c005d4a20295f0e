#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adit/slam/loop_closure.hpp"

namespace adit::slam {
namespace {

Eigen::Isometry3d pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

// A 30 m drift (floor, walls, a roof) with boxes on the walls, sampled every 0.15 m.
std::vector<Eigen::Vector3d> drift(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-15, 15);
  std::vector<std::pair<double, double>> boxes;  // x, side
  for (int i = 0; i < 8; ++i) boxes.emplace_back(u(rng), i % 2 ? 1.0 : -1.0);
  std::vector<Eigen::Vector3d> pts;
  for (double x = -15; x <= 15; x += 0.15) {
    for (double y = -2.5; y <= 2.5; y += 0.15) {
      pts.emplace_back(x, y, -2.0);
      pts.emplace_back(x, y, 2.0);
    }
    for (double z = -2.0; z <= 2.0; z += 0.15) {
      double in_l = 0, in_r = 0;
      for (const auto& [bx, side] : boxes)
        if (std::abs(x - bx) < 0.6 && z < 0.5) (side > 0 ? in_l : in_r) = 0.5;
      pts.emplace_back(x, 2.5 - in_l, z);
      pts.emplace_back(x, -2.5 + in_r, z);
    }
  }
  return pts;
}

// Keyframes 0 and 9 see the drift from true poses 1 m and 4 deg apart; 1..8 are empty and
// stand 10 m apart along the path in between.
std::vector<Keyframe> keyframes(const std::vector<Eigen::Vector3d>& world_a,
                                const std::vector<Eigen::Vector3d>& world_b,
                                const Eigen::Isometry3d& Ta, const Eigen::Isometry3d& Tb) {
  std::vector<Keyframe> kfs(10);
  for (std::size_t k = 0; k < kfs.size(); ++k) kfs[k].path_m = 10.0 * static_cast<double>(k);
  for (const auto& p : world_a) kfs[0].points.push_back(Ta.inverse() * p);
  for (const auto& p : world_b) kfs[9].points.push_back(Tb.inverse() * p);
  return kfs;
}

std::vector<Eigen::Isometry3d> estimate(const Eigen::Isometry3d& Ta, const Eigen::Isometry3d& Tb) {
  std::vector<Eigen::Isometry3d> T;
  for (int k = 0; k < 10; ++k) T.push_back(pose(100 + 10 * k, 50, 0));  // far from 0 and 9
  T[0] = Ta;
  T[9] = Tb;
  return T;
}

TEST(LoopClosure, CandidatesAreCloseInSpaceAndFarAlongThePath) {
  const Eigen::Isometry3d Ta = pose(0, 0, 0), Tb = pose(1.0, 0.2, 0.07);
  const auto kfs = keyframes(drift(1), drift(1), Ta, Tb);
  auto T = estimate(Ta, Tb);
  LoopClosureConfig every;
  every.stride = 1;
  EXPECT_TRUE(loop_candidates(kfs, T).empty());  // stride 2 tests keyframes 0, 2, ..., 8
  auto cands = loop_candidates(kfs, T, every);
  ASSERT_EQ(cands.size(), 1u);
  EXPECT_EQ(cands[0].from, 0u);
  EXPECT_EQ(cands[0].to, 9u);
  EXPECT_NEAR(cands[0].path_gap_m, 90.0, 1e-9);
  LoopClosureConfig far = every;
  far.min_path_m = 95;  // the pair is only 90 m apart along the path
  EXPECT_TRUE(loop_candidates(kfs, T, far).empty());
  T[9] = pose(20, 0, 0);  // too far apart in space
  EXPECT_TRUE(loop_candidates(kfs, T, every).empty());
  EXPECT_THROW(loop_candidates(kfs, {}), std::invalid_argument);
}

TEST(LoopClosure, VerificationRecoversTheRelativePoseFromADriftedGuess) {
  const Eigen::Isometry3d Ta = pose(0, 0, 0), Tb = pose(1.0, 0.2, 0.07);
  const auto kfs = keyframes(drift(1), drift(1), Ta, Tb);
  // The estimate of keyframe 9 has drifted 0.8 m and 3 deg.
  const auto T = estimate(Ta, pose(1.6, -0.3, 0.02));
  const LoopResult r = verify_loop(kfs, T, {0, 9, 90, 1.0});
  ASSERT_TRUE(r.accepted) << r.reason;
  const Eigen::Isometry3d truth = Ta.inverse() * Tb;
  EXPECT_LT((r.T_from_to.translation() - truth.translation()).norm(), 0.03);
  EXPECT_LT(Eigen::AngleAxisd(r.T_from_to.rotation().transpose() * truth.rotation()).angle(),
            0.003);
  EXPECT_GT(r.fitness, 0.8);
  EXPECT_GT(r.correction_m, 0.5);
  EXPECT_GT(r.information.diagonal().minCoeff(), 0.0);
}

TEST(LoopClosure, DifferentPlacesAreRejectedWithAReason) {
  const Eigen::Isometry3d Ta = pose(0, 0, 0), Tb = pose(1.0, 0.2, 0.07);
  // Keyframe 9 sees another drift (a wider one, other boxes): no consistent alignment.
  std::vector<Eigen::Vector3d> other;
  for (const auto& p : drift(7)) other.emplace_back(p.x(), 1.6 * p.y(), 1.3 * p.z());
  const auto kfs = keyframes(drift(1), other, Ta, Tb);
  const LoopResult r = verify_loop(kfs, estimate(Ta, Tb), {0, 9, 90, 1.0});
  EXPECT_FALSE(r.accepted);
  EXPECT_FALSE(r.reason.empty());
  // Too few points is a reason too.
  std::vector<Keyframe> empty(10);
  for (std::size_t k = 0; k < 10; ++k) empty[k].path_m = 10.0 * static_cast<double>(k);
  const LoopResult e = verify_loop(empty, estimate(Ta, Tb), {0, 9, 90, 1.0});
  EXPECT_FALSE(e.accepted);
  EXPECT_NE(e.reason.find("too few"), std::string::npos);
  EXPECT_THROW(verify_loop(kfs, estimate(Ta, Tb), {0, 12, 90, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace adit::slam
