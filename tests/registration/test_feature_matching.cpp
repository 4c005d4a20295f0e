#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <thread>

#include "adit/registration/downsample.hpp"
#include "adit/registration/feature_matching.hpp"
#include "adit/registration/fpfh.hpp"
#include "adit/registration/normals.hpp"

namespace reg = adit::registration;
using reg::Features;
using reg::Points;

namespace {

// FPFH of a box drift (4.5 m x 4 m) with bumpy walls, `length` m long, sampled at random
// (density ~ 60 points/m^2) and voxelized at 0.5 m: realistic, low-intrinsic-dimension
// descriptors.
reg::FpfhResult drift_features(std::uint32_t seed, float length) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const auto bump = [](float a, float b) {
    return 0.25f * std::sin(1.3f * a) * std::cos(0.9f * b) + 0.15f * std::sin(0.37f * a + 2.f * b);
  };
  Points points;
  const int n = static_cast<int>(length * 17.f * 60.f);
  for (int i = 0; i < n; ++i) {
    const float x = length * u(rng), s = 17.f * u(rng);
    if (s < 4.5f)
      points.emplace_back(x, s - 2.25f, bump(x, s));  // floor
    else if (s < 8.5f)
      points.emplace_back(x, 2.25f + bump(x, s), s - 4.5f);  // left wall
    else if (s < 13.f)
      points.emplace_back(x, s - 10.75f, 4.f + bump(x, s));  // roof
    else
      points.emplace_back(x, -2.25f + bump(x, s), s - 13.f);  // right wall
  }
  const auto down = reg::downsample(points);
  const auto est = reg::estimate_normals(down.points);
  const auto normals = reg::orient_toward_interior(down.points, est.normals);
  return reg::compute_fpfh(down.points, normals);
}

// Brute-force k nearest columns of `target` for column q of `queries` (squared L2).
std::vector<std::pair<float, int>> brute_knn(const Features& target,
                                             const std::vector<std::uint8_t>& valid,
                                             const Eigen::VectorXf& query, int k) {
  std::vector<std::pair<float, int>> all;
  for (Eigen::Index c = 0; c < target.cols(); ++c) {
    if (!valid.empty() && !valid[c]) continue;
    all.emplace_back((target.col(c) - query).squaredNorm(), static_cast<int>(c));
  }
  std::partial_sort(all.begin(), all.begin() + std::min<std::size_t>(k, all.size()), all.end());
  all.resize(std::min<std::size_t>(k, all.size()));
  return all;
}

class FeatureMatching : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = new reg::FpfhResult(drift_features(100, 120.f));
    scan_ = new reg::FpfhResult(drift_features(200, 25.f));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete scan_;
  }
  static reg::FpfhResult* map_;
  static reg::FpfhResult* scan_;
};
reg::FpfhResult* FeatureMatching::map_ = nullptr;
reg::FpfhResult* FeatureMatching::scan_ = nullptr;

}  // namespace

TEST_F(FeatureMatching, ExactModeEqualsBruteForce) {
  ASSERT_GT(map_->features.cols(), 5000);
  reg::FeatureIndexConfig exact;
  exact.search = reg::FeatureSearch::exact;
  const reg::FeatureIndex index(map_->features, map_->valid, exact);
  EXPECT_EQ(index.size(), map_->valid.size() - map_->num_invalid);
  const int k = 5;
  const auto nb = index.knn(scan_->features, k);
  for (Eigen::Index q = 0; q < scan_->features.cols(); ++q) {
    const auto truth = brute_knn(map_->features, map_->valid, scan_->features.col(q), k);
    for (int j = 0; j < k; ++j) {
      // Same distance rank by rank; same index unless two map features tie.
      EXPECT_NEAR(nb.squared_distances(j, q), truth[j].first, 1e-3f + 1e-5f * truth[j].first);
      if (nb.indices(j, q) != truth[j].second) {
        EXPECT_NEAR((map_->features.col(nb.indices(j, q)) - scan_->features.col(q)).squaredNorm(),
                    truth[j].first, 1e-3f + 1e-5f * truth[j].first);
      }
      EXPECT_TRUE(map_->valid[nb.indices(j, q)]);  // invalid map features are not indexed
    }
  }
}

TEST_F(FeatureMatching, ApproximateDefaultsRecallAtLeast85Percent) {
  reg::FeatureIndexConfig exact;
  exact.search = reg::FeatureSearch::exact;
  const reg::FeatureIndex truth(map_->features, map_->valid, exact);
  const reg::FeatureIndex approx(map_->features, map_->valid);  // 4 trees, 128 checks
  const auto a = truth.knn(scan_->features, 1);
  const auto b = approx.knn(scan_->features, 1);
  int same = 0;
  for (Eigen::Index q = 0; q < a.indices.cols(); ++q) same += a.indices(0, q) == b.indices(0, q);
  const double recall = double(same) / double(a.indices.cols());
  std::printf("approximate recall@1 at 4 trees / 128 checks: %.3f (%ld map features)\n", recall,
              static_cast<long>(approx.size()));
  EXPECT_GE(recall, 0.85);
}

TEST_F(FeatureMatching, MutualAndRatioFiltersDoWhatTheySay) {
  reg::FeatureIndexConfig exact;
  exact.search = reg::FeatureSearch::exact;
  const reg::FeatureIndex index(map_->features, map_->valid, exact);
  reg::MatchConfig plain;
  const auto all = index.match(scan_->features, scan_->valid, plain);
  EXPECT_EQ(all.size(), scan_->valid.size() - scan_->num_invalid);  // one per valid source

  reg::MatchConfig mutual;
  mutual.mutual = true;
  const auto kept = index.match(scan_->features, scan_->valid, mutual);
  std::set<std::pair<int, int>> kept_set;
  for (const auto& c : kept) kept_set.insert({c.source, c.target});
  int expected = 0;
  for (const auto& c : all) {
    // Brute force: is c.source the nearest valid source feature of c.target?
    const auto back = brute_knn(scan_->features, scan_->valid, map_->features.col(c.target), 1);
    const bool is_mutual = back[0].second == c.source;
    expected += is_mutual;
    EXPECT_EQ(kept_set.count({c.source, c.target}), is_mutual ? 1u : 0u);
  }
  EXPECT_EQ(static_cast<int>(kept.size()), expected);
  EXPECT_GT(expected, 0);
  EXPECT_LT(kept.size(), all.size());

  reg::MatchConfig ratio;
  ratio.ratio = 0.9f;
  const auto distinct = index.match(scan_->features, scan_->valid, ratio);
  std::set<int> passed;
  for (const auto& c : distinct) passed.insert(c.source);
  int ratio_expected = 0;
  for (const auto& c : all) {
    const auto two = brute_knn(map_->features, map_->valid, scan_->features.col(c.source), 2);
    const bool ok = std::sqrt(two[0].first) < 0.9f * std::sqrt(two[1].first);
    // Skip near-boundary cases where float rounding decides.
    if (std::abs(std::sqrt(two[0].first) - 0.9f * std::sqrt(two[1].first)) < 1e-3f) continue;
    ratio_expected += ok;
    EXPECT_EQ(passed.count(c.source), ok ? 1u : 0u);
  }
  EXPECT_GT(ratio_expected, 0);
  EXPECT_LT(distinct.size(), all.size());

  // k = 3: three per source, sorted by distance, distinct targets.
  reg::MatchConfig three;
  three.k = 3;
  const auto k3 = index.match(scan_->features, scan_->valid, three);
  ASSERT_EQ(k3.size(), 3 * all.size());
  for (std::size_t i = 0; i < k3.size(); i += 3) {
    EXPECT_EQ(k3[i].source, k3[i + 2].source);
    EXPECT_LE(k3[i].feature_distance, k3[i + 1].feature_distance);
    EXPECT_LE(k3[i + 1].feature_distance, k3[i + 2].feature_distance);
    EXPECT_EQ(k3[i].target, all[i / 3].target);
  }
}

TEST_F(FeatureMatching, ConcurrentQueriesOnOneIndexAgree) {
  const reg::FeatureIndex index(map_->features, map_->valid);  // approximate
  reg::MatchConfig config;
  config.k = 2;
  const auto reference = index.match(scan_->features, scan_->valid, config);
  std::vector<reg::Correspondences> results(4);
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t) {
    pool.emplace_back([&, t] {
      reg::MatchConfig c = config;
      c.num_threads = 1 + t % 2;  // also splits within the call
      results[t] = index.match(scan_->features, scan_->valid, c);
    });
  }
  for (auto& th : pool) th.join();
  for (const auto& r : results) {
    ASSERT_EQ(r.size(), reference.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      EXPECT_EQ(r[i].source, reference[i].source);
      EXPECT_EQ(r[i].target, reference[i].target);
    }
  }
}

TEST_F(FeatureMatching, SerializeRestoreRoundTripAndRefusals) {
  for (const auto search : {reg::FeatureSearch::approximate, reg::FeatureSearch::exact}) {
    reg::FeatureIndexConfig config;
    config.search = search;
    const reg::FeatureIndex built(map_->features, map_->valid, config);
    const std::vector<std::uint8_t> bytes = built.serialize();
    const auto restored = reg::FeatureIndex::restore(map_->features, map_->valid, config, bytes);
    EXPECT_EQ(restored.size(), built.size());
    const auto a = built.knn(scan_->features, 3);
    const auto b = restored.knn(scan_->features, 3);
    EXPECT_EQ(a.indices, b.indices);  // same trees, same answers
    EXPECT_EQ(a.squared_distances, b.squared_distances);

    std::vector<std::uint8_t> corrupt = bytes;
    corrupt[corrupt.size() / 2] ^= 0x5a;
    EXPECT_THROW(reg::FeatureIndex::restore(map_->features, map_->valid, config, corrupt),
                 std::invalid_argument);
    const std::vector<std::uint8_t> truncated(bytes.begin(), bytes.begin() + bytes.size() / 3);
    EXPECT_THROW(reg::FeatureIndex::restore(map_->features, map_->valid, config, truncated),
                 std::invalid_argument);
    Features other = map_->features;
    other(0, 0) += 1.f;
    std::vector<std::uint8_t> other_valid = map_->valid;
    EXPECT_THROW(reg::FeatureIndex::restore(other, map_->valid, config, bytes),
                 std::invalid_argument);
    other_valid[0] = other_valid[0] ? 0 : 1;
    EXPECT_THROW(reg::FeatureIndex::restore(map_->features, other_valid, config, bytes),
                 std::invalid_argument);
    reg::FeatureIndexConfig different = config;
    different.trees = 8;
    different.leaf_size = 20;
    EXPECT_THROW(reg::FeatureIndex::restore(map_->features, map_->valid, different, bytes),
                 std::invalid_argument);
  }
}

TEST(FeatureIndexEdges, SmallAndBadInput) {
  Features f = Features::Zero(reg::kFpfhBins, 3);
  f(0, 1) = 1.f, f(1, 2) = 2.f;
  const reg::FeatureIndex index(f, {1, 0, 1});
  EXPECT_EQ(index.size(), 2u);
  const auto nb = index.knn(f, 4, -1);  // k larger than the index: -1 padded
  EXPECT_EQ(nb.indices(0, 0), 0);
  EXPECT_EQ(nb.indices(1, 0), 2);
  EXPECT_EQ(nb.indices(2, 0), -1);
  EXPECT_TRUE(std::isinf(nb.squared_distances(3, 0)));
  Features bad = f;
  bad(3, 0) = std::nanf("");
  EXPECT_THROW(reg::FeatureIndex{bad}, std::invalid_argument);
  EXPECT_THROW(reg::FeatureIndex(f, {1, 0}), std::invalid_argument);
  EXPECT_THROW(index.knn(f, 0), std::invalid_argument);
  EXPECT_THROW(index.match(f, {1}), std::invalid_argument);
  const reg::FeatureIndex empty(f, {0, 0, 0});
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_TRUE(empty.match(f, {}).empty());
}

TEST_F(FeatureMatching, SeededIndicesSerializeToTheSameBytes) {
  for (const auto search : {reg::FeatureSearch::approximate, reg::FeatureSearch::exact}) {
    reg::FeatureIndexConfig config;
    config.search = search;
    const auto a = reg::FeatureIndex(map_->features, map_->valid, config).serialize();
    const auto b = reg::FeatureIndex(map_->features, map_->valid, config).serialize();
    EXPECT_TRUE(a == b) << "the same descriptors and seed built different bytes";
    config.seed = 2;
    const reg::FeatureIndex other(map_->features, map_->valid, config);
    if (search == reg::FeatureSearch::approximate) {
      EXPECT_FALSE(a == other.serialize()) << "another seed built the same trees";
    }
    // Zeroing the leaves' unused split values changes no answer.
    const auto restored =
        reg::FeatureIndex::restore(map_->features, map_->valid, config, other.serialize());
    EXPECT_EQ(restored.knn(scan_->features, 3).indices, other.knn(scan_->features, 3).indices);
  }
}
