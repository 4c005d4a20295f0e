// The map's own look-alikes of a place (look_alikes.hpp): a map holding one drift twice
// finds the copy, and the transform between them, from either side; a map holding it once
// finds only slides along it, which fit worse than the twin's copy.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "adit/localize/look_alikes.hpp"
#include "synthetic_drift.hpp"
#include "synthetic_package.hpp"
#include "twin_drift.hpp"

using namespace adit;

namespace {

localize::MapDescriptors descriptors(const map::MapPackage& m) {
  return {m.point_index(), m.features(), m.feature_valid(), m.feature_index()};
}

std::vector<localize::LookAlike> search(const map::MapPackage& m, const Eigen::Vector3d& centre,
                                        const localize::LookAlikeConfig& config = {}) {
  registration::MatchConfig matching;
  matching.k = 3;
  registration::RansacConfig ransac;
  ransac.num_threads = 2;
  return localize::look_alikes(descriptors(m), centre, 15.0, matching, ransac, config);
}

double angle_deg(const Eigen::Isometry3d& T) {
  return Eigen::AngleAxisd(T.linear()).angle() * 180 / M_PI;
}

}  // namespace

TEST(LookAlikes, TwinDriftsFindTheirCopyFromEitherSide) {
  std::mt19937 rng(5);
  const std::vector<Eigen::Vector3d> a = test::drift(60.0, 0.1, rng);
  const test::SyntheticPackage packed(test::twin_map(a), "look-alikes-twins");
  const map::MapPackage& m = *packed.package();
  // The place by the stub, in the map frame, on the first copy and on the second.
  const Eigen::Vector3d first = test::kGridOrigin + Eigen::Vector3d(32.0, 0.0, 1.5) - m.origin();
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d centre = side > 0 ? first : first + test::kTwinOffset;
    const auto found = search(m, centre);
    ASSERT_FALSE(found.empty()) << "side " << side;
    const Eigen::Isometry3d& S = found.front().T_map_map;
    // S takes the place onto its copy: a shift by the offset, no turn.
    EXPECT_LT((S * centre - (centre + side * test::kTwinOffset)).norm(), 0.1) << "side " << side;
    EXPECT_LT(angle_deg(S), 0.5) << "side " << side;
    EXPECT_GT(found.front().fitness, 0.9);
  }
}

TEST(LookAlikes, ADriftHeldOnceFitsItsSlidesWorseThanATwinFitsItsCopy) {
  std::mt19937 rng(5);
  const std::vector<Eigen::Vector3d> a = test::drift(60.0, 0.1, rng);
  const test::SyntheticPackage twins(test::twin_map(a), "look-alikes-pair");
  const test::SyntheticPackage packed(test::as_cloud(a, test::kGridOrigin), "look-alikes-once");
  const map::MapPackage& m = *packed.package();
  const Eigen::Vector3d place = test::kGridOrigin + Eigen::Vector3d(32.0, 0.0, 1.5);
  const Eigen::Vector3d centre = place - m.origin();
  const auto copy = search(*twins.package(), place - twins.package()->origin());
  ASSERT_FALSE(copy.empty());
  // Slides along the drift put its plain walls on plain walls; the niche, the stub and the
  // block keep them below the twin's fit. Those above the threshold are candidates that the
  // Localizer refines and judges.
  localize::LookAlikeConfig all;
  all.min_fitness = 0;
  const auto slides = search(m, centre, all);
  ASSERT_FALSE(slides.empty());
  double best = 0;
  for (const auto& f : slides) {
    best = std::max(best, f.fitness);
    const Eigen::Vector3d moved = f.T_map_map * centre - centre;
    EXPECT_GT(moved.norm(), 5.0) << "the place itself is excluded";
  }
  std::printf("best slide along the drift: fitness %.3f, the twin's copy %.3f (threshold %.2f)\n",
              best, copy.front().fitness, localize::LookAlikeConfig{}.min_fitness);
  EXPECT_LT(best, copy.front().fitness - 0.05);
  EXPECT_GT(best, 0.5) << "a slide along the same drift should still fit most of it";
  localize::LookAlikeConfig strict;
  strict.min_fitness = best + 0.01;
  EXPECT_TRUE(search(m, centre, strict).empty());
}

TEST(LookAlikes, AnEmptyPlaceOrADisabledSearchFindsNothing) {
  std::mt19937 rng(5);
  const std::vector<Eigen::Vector3d> a = test::drift(60.0, 0.1, rng);
  const test::SyntheticPackage packed(test::twin_map(a), "look-alikes-empty");
  const map::MapPackage& m = *packed.package();
  // 500 m above the mine: no surface within 15 m.
  EXPECT_TRUE(search(m, Eigen::Vector3d(0, 0, 500)).empty());
  localize::LookAlikeConfig off;
  off.enabled = false;
  const Eigen::Vector3d centre = test::kGridOrigin + Eigen::Vector3d(32.0, 0.0, 1.5) - m.origin();
  EXPECT_TRUE(localize::look_alikes(descriptors(m), centre, 15.0, {}, {}, off).empty());
  EXPECT_THROW(localize::look_alikes(descriptors(m), centre, 0.0, {}, {}, {}),
               std::invalid_argument);
  localize::LookAlikeConfig bad;
  bad.min_fitness = 1.5;
  EXPECT_THROW(localize::look_alikes(descriptors(m), centre, 15.0, {}, {}, bad),
               std::invalid_argument);
}
