#pragma once
// Correspondences in FPFH space (33-D, float) with FLANN.
//
// FeatureIndex is built once from the map's (target's) descriptors and then queried by
// any number of threads: queries are const and each call uses its own result buffers
// (FLANN's knnSearch on a built index only reads the index; checked in FLANN 1.9.2's
// kdtree_index.h / kdtree_single_index.h: the search heap and visited set are locals).
//
// Exact mode: one kd-tree (KDTreeSingleIndex), exact nearest neighbours, deterministic.
// Approximate mode: randomized kd-trees, `checks` leaves visited per query (NOTES.md:
// 4 trees at 32 / 128 / 512 checks kept 67 / 90 / 96% of exact matches at 6.5e5 map
// features). The trees' random splits are seeded (`seed`): the same descriptors, config
// and seed build the same index, and one built index always answers a query the same way.
//
// Persistence: serialize() returns the index structure (FLANN's own LZ4-compressed format
// behind a header with the config, the row count and FNV-1a checksums of the indexed
// descriptors and of the payload), without the descriptors themselves; restore() rebuilds
// the index from the same descriptors, flags and config plus those bytes, and refuses
// other descriptors or corrupt bytes. bench/features times build vs restore for 1e5
// features (the map package's <= 0.5 s load budget).

#include <cstdint>
#include <memory>
#include <vector>

#include "adit/registration/types.hpp"

namespace adit::registration {

enum class FeatureSearch : std::uint8_t {
  exact,        ///< single kd-tree, exact
  approximate,  ///< randomized kd-trees, `checks` per query
};

struct FeatureIndexConfig {
  FeatureSearch search = FeatureSearch::approximate;
  int trees = 4;           ///< randomized kd-trees (approximate mode)
  int leaf_size = 10;      ///< max points per leaf (exact mode)
  std::uint32_t seed = 1;  ///< the randomized trees' splits (approximate mode)
};

struct MatchConfig {
  int k = 1;            ///< nearest target features per source feature
  int checks = 128;     ///< leaves visited per query, approximate mode only (-1: all)
  bool mutual = false;  ///< keep (s, t) only if s is among the k nearest source features of t
  /// Lowe's ratio test on feature distances (not squared): a source feature keeps its
  /// matches only if d(1st) < ratio * d(2nd); 0 disables it. 0.8-0.95 are usual.
  float ratio = 0.f;
  int num_threads = 1;  ///< threads splitting the queries, >= 1
};

/// k nearest neighbours of each query: column q holds query q's neighbours, nearest
/// first. Indices are columns of the indexed Features; -1 (and +inf) where fewer exist.
struct FeatureNeighbors {
  Eigen::MatrixXi indices;
  Eigen::MatrixXf squared_distances;
};

class FeatureIndex {
 public:
  /// Indexes the columns of `features` whose `valid` entry is non-zero (all of them when
  /// `valid` is empty); copies them. Throws std::invalid_argument on non-finite
  /// descriptors, a size mismatch or a bad config.
  explicit FeatureIndex(const Features& features, const std::vector<std::uint8_t>& valid = {},
                        const FeatureIndexConfig& config = {});
  ~FeatureIndex();
  FeatureIndex(FeatureIndex&&) noexcept;
  FeatureIndex& operator=(FeatureIndex&&) noexcept;
  FeatureIndex(const FeatureIndex&) = delete;
  FeatureIndex& operator=(const FeatureIndex&) = delete;

  /// Restores an index saved by serialize() over the same features, flags and config.
  /// Throws std::invalid_argument when the bytes are truncated, corrupt or belong to
  /// other descriptors or another config.
  static FeatureIndex restore(const Features& features, const std::vector<std::uint8_t>& valid,
                              const FeatureIndexConfig& config,
                              const std::vector<std::uint8_t>& serialized);

  /// The index structure as bytes (see the file comment); small next to the descriptors.
  /// Queries may run meanwhile; two serialize() calls on one index may not (FLANN sets a
  /// parameter of the exact index while saving).
  std::vector<std::uint8_t> serialize() const;

  std::size_t size() const;  ///< number of indexed (valid) features
  const FeatureIndexConfig& config() const;

  /// The k nearest indexed features of every column of `queries`.
  FeatureNeighbors knn(const Features& queries, int k, int checks = 128, int threads = 1) const;

  /// Correspondences source -> this index's features: for each valid source feature its k
  /// nearest target features, then the ratio and mutual filters if enabled (the mutual
  /// check builds a temporary index over the source's valid features with this index's
  /// config). Sorted by source index, then by feature distance.
  Correspondences match(const Features& source, const std::vector<std::uint8_t>& source_valid,
                        const MatchConfig& config = {}) const;

 private:
  FeatureIndex(const Features& features, const std::vector<std::uint8_t>& valid,
               const FeatureIndexConfig& config, const std::vector<std::uint8_t>* restored);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit::registration
