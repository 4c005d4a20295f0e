#include "adit/registration/feature_matching.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "adit/registration/parallel.hpp"
#include "flann_deterministic.hpp"

namespace adit::registration {
namespace {

constexpr int kQueriesPerChunk = 256;
constexpr float kInf = std::numeric_limits<float>::infinity();

void require_finite(const Features& features, const char* what) {
  for (Eigen::Index c = 0; c < features.cols(); ++c) {
    if (!features.col(c).allFinite()) {
      throw std::invalid_argument(std::string(what) + ": descriptor " + std::to_string(c) +
                                  " is not finite");
    }
  }
}

using Distance = flann::L2<float>;
using NNIndex = flann::NNIndex<Distance>;

std::unique_ptr<NNIndex> make_index(const flann::Matrix<float>& data,
                                    const FeatureIndexConfig& config) {
  if (config.search == FeatureSearch::exact) {
    return std::make_unique<flann::KDTreeSingleIndex<Distance>>(
        data, flann::KDTreeSingleIndexParams(config.leaf_size));
  }
  return std::make_unique<flann::KDTreeIndex<Distance>>(data,
                                                        flann::KDTreeIndexParams(config.trees));
}

// FNV-1a, 64 bit.
std::uint64_t fnv1a(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

constexpr char kMagic[8] = {'A', 'D', 'F', 'I', 'D', 'X', '0', '1'};

struct BlobHeader {  // stored as raw bytes, little-endian (x86-64, aarch64)
  char magic[8];
  std::uint32_t search;
  std::uint32_t trees;
  std::uint32_t leaf_size;
  std::uint32_t reserved;
  std::uint64_t rows;
  std::uint64_t features_hash;
  std::uint64_t payload_size;
  std::uint64_t payload_hash;
};

}  // namespace

struct FeatureIndex::Impl {
  FeatureIndexConfig config;
  Features data;             // indexed descriptors, contiguous (row-major n x 33 for FLANN)
  std::vector<int> columns;  // data column -> column of the caller's Features
  std::vector<int> row_of;   // caller's column -> data column, -1 if not indexed
  std::unique_ptr<NNIndex> index;

  flann::Matrix<float> matrix() {
    return flann::Matrix<float>(data.data(), columns.size(), kFpfhBins);
  }
};

FeatureIndex::FeatureIndex(const Features& features, const std::vector<std::uint8_t>& valid,
                           const FeatureIndexConfig& config,
                           const std::vector<std::uint8_t>* restored)
    : impl_(std::make_unique<Impl>()) {
  if (!valid.empty() && valid.size() != static_cast<std::size_t>(features.cols())) {
    throw std::invalid_argument("FeatureIndex: " + std::to_string(valid.size()) +
                                " validity flags for " + std::to_string(features.cols()) +
                                " descriptors");
  }
  if (config.trees < 1 || config.trees > 64 || config.leaf_size < 1) {
    throw std::invalid_argument("FeatureIndex: need 1 <= trees <= 64 and leaf_size >= 1");
  }
  require_finite(features, "FeatureIndex");
  impl_->config = config;
  impl_->row_of.assign(static_cast<std::size_t>(features.cols()), -1);
  for (Eigen::Index c = 0; c < features.cols(); ++c) {
    if (valid.empty() || valid[static_cast<std::size_t>(c)]) {
      impl_->row_of[static_cast<std::size_t>(c)] = static_cast<int>(impl_->columns.size());
      impl_->columns.push_back(static_cast<int>(c));
    }
  }
  impl_->data.resize(kFpfhBins, static_cast<Eigen::Index>(impl_->columns.size()));
  for (std::size_t j = 0; j < impl_->columns.size(); ++j) {
    impl_->data.col(static_cast<Eigen::Index>(j)) = features.col(impl_->columns[j]);
  }
  if (impl_->columns.empty()) return;
  impl_->index = make_index(impl_->matrix(), config);
  if (restored == nullptr) {
    const detail::SeededTrees seeded(config.seed);
    impl_->index->buildIndex();
    if (auto* trees = dynamic_cast<flann::KDTreeIndex<Distance>*>(impl_->index.get()))
      detail::zero_leaf_values(*trees);
    return;
  }
  // Restore a serialised structure over the same descriptors.
  BlobHeader header{};
  if (restored->size() < sizeof(header)) {
    throw std::invalid_argument("FeatureIndex: serialised index is truncated (no header)");
  }
  std::memcpy(&header, restored->data(), sizeof(header));
  const std::size_t payload = restored->size() - sizeof(header);
  if (std::memcmp(header.magic, kMagic, sizeof(kMagic)) != 0) {
    throw std::invalid_argument("FeatureIndex: serialised index has a wrong magic number");
  }
  if (header.search != static_cast<std::uint32_t>(config.search) ||
      header.trees != static_cast<std::uint32_t>(config.trees) ||
      header.leaf_size != static_cast<std::uint32_t>(config.leaf_size)) {
    throw std::invalid_argument("FeatureIndex: serialised index was built with another config");
  }
  if (header.payload_size != payload) {
    throw std::invalid_argument("FeatureIndex: serialised index is truncated (" +
                                std::to_string(payload) + " of " +
                                std::to_string(header.payload_size) + " bytes)");
  }
  if (header.rows != impl_->columns.size() ||
      header.features_hash !=
          fnv1a(impl_->data.data(), sizeof(float) * static_cast<std::size_t>(impl_->data.size()))) {
    throw std::invalid_argument(
        "FeatureIndex: serialised index belongs to other descriptors or validity flags");
  }
  const unsigned char* body = restored->data() + sizeof(header);
  if (header.payload_hash != fnv1a(body, payload)) {
    throw std::invalid_argument("FeatureIndex: serialised index is corrupt (checksum mismatch)");
  }
  FILE* stream = fmemopen(const_cast<unsigned char*>(body), payload, "rb");
  if (stream == nullptr) throw std::runtime_error("FeatureIndex: fmemopen failed");
  try {
    impl_->index->loadIndex(stream);
  } catch (const std::exception& e) {
    std::fclose(stream);
    throw std::invalid_argument(std::string("FeatureIndex: cannot restore index: ") + e.what());
  }
  std::fclose(stream);
}

FeatureIndex::FeatureIndex(const Features& features, const std::vector<std::uint8_t>& valid,
                           const FeatureIndexConfig& config)
    : FeatureIndex(features, valid, config, nullptr) {}

FeatureIndex FeatureIndex::restore(const Features& features, const std::vector<std::uint8_t>& valid,
                                   const FeatureIndexConfig& config,
                                   const std::vector<std::uint8_t>& serialized) {
  return FeatureIndex(features, valid, config, &serialized);
}

std::vector<std::uint8_t> FeatureIndex::serialize() const {
  BlobHeader header{};
  std::memcpy(header.magic, kMagic, sizeof(kMagic));
  header.search = static_cast<std::uint32_t>(impl_->config.search);
  header.trees = static_cast<std::uint32_t>(impl_->config.trees);
  header.leaf_size = static_cast<std::uint32_t>(impl_->config.leaf_size);
  header.rows = impl_->columns.size();
  header.features_hash =
      fnv1a(impl_->data.data(), sizeof(float) * static_cast<std::size_t>(impl_->data.size()));
  std::vector<std::uint8_t> out(sizeof(header));
  if (impl_->index) {
    char* buffer = nullptr;
    std::size_t length = 0;
    FILE* stream = open_memstream(&buffer, &length);
    if (stream == nullptr) throw std::runtime_error("FeatureIndex: open_memstream failed");
    impl_->index->saveIndex(stream);
    std::fclose(stream);
    out.insert(out.end(), buffer, buffer + length);
    std::free(buffer);
  }
  header.payload_size = out.size() - sizeof(header);
  header.payload_hash = fnv1a(out.data() + sizeof(header), header.payload_size);
  std::memcpy(out.data(), &header, sizeof(header));
  return out;
}

FeatureIndex::~FeatureIndex() = default;
FeatureIndex::FeatureIndex(FeatureIndex&&) noexcept = default;
FeatureIndex& FeatureIndex::operator=(FeatureIndex&&) noexcept = default;

std::size_t FeatureIndex::size() const {
  return impl_->columns.size();
}
const FeatureIndexConfig& FeatureIndex::config() const {
  return impl_->config;
}

FeatureNeighbors FeatureIndex::knn(const Features& queries, int k, int checks, int threads) const {
  if (k < 1 || threads < 1 || checks == 0 || checks < -1) {
    throw std::invalid_argument("FeatureIndex::knn: need k >= 1, threads >= 1, checks > 0 or -1");
  }
  require_finite(queries, "FeatureIndex::knn: query");
  const auto num_queries = queries.cols();
  FeatureNeighbors out{Eigen::MatrixXi::Constant(k, num_queries, -1),
                       Eigen::MatrixXf::Constant(k, num_queries, kInf)};
  if (size() == 0 || num_queries == 0) return out;

  const int kk = std::min<int>(k, static_cast<int>(size()));
  // Exact index: checks are irrelevant. Approximate with checks == -1: visit every point
  // (FLANN's own "unlimited" would print a warning for more than one tree).
  int effective_checks = checks < 0 ? static_cast<int>(size()) : checks;
  if (impl_->config.search == FeatureSearch::exact)
    effective_checks = flann::FLANN_CHECKS_UNLIMITED;
  flann::SearchParams params(effective_checks, 0.f, true);
  params.cores = 1;  // threads are ours, not OpenMP's
  const int chunks = static_cast<int>((num_queries + kQueriesPerChunk - 1) / kQueriesPerChunk);
  detail::parallel_chunks(chunks, threads, [&](int chunk) {
    const Eigen::Index begin = Eigen::Index{chunk} * kQueriesPerChunk;
    const auto n =
        static_cast<std::size_t>(std::min<Eigen::Index>(kQueriesPerChunk, num_queries - begin));
    // FLANN takes a non-const pointer but only reads the queries.
    const flann::Matrix<float> query(const_cast<float*>(queries.col(begin).data()), n, kFpfhBins);
    std::vector<std::size_t> indices(n * kk);
    std::vector<float> distances(n * kk);
    flann::Matrix<std::size_t> index_matrix(indices.data(), n, kk);
    flann::Matrix<float> distance_matrix(distances.data(), n, kk);
    impl_->index->knnSearch(query, index_matrix, distance_matrix, kk, params);
    for (std::size_t q = 0; q < n; ++q) {
      for (int j = 0; j < kk; ++j) {
        const std::size_t row = indices[q * kk + j];
        if (row >= impl_->columns.size()) continue;  // fewer than kk found
        out.indices(j, begin + static_cast<Eigen::Index>(q)) = impl_->columns[row];
        out.squared_distances(j, begin + static_cast<Eigen::Index>(q)) = distances[q * kk + j];
      }
    }
  });
  return out;
}

Correspondences FeatureIndex::match(const Features& source,
                                    const std::vector<std::uint8_t>& source_valid,
                                    const MatchConfig& config) const {
  if (!source_valid.empty() && source_valid.size() != static_cast<std::size_t>(source.cols())) {
    throw std::invalid_argument("FeatureIndex::match: " + std::to_string(source_valid.size()) +
                                " validity flags for " + std::to_string(source.cols()) +
                                " descriptors");
  }
  if (config.k < 1 || !(config.ratio >= 0.f) || config.ratio > 1.f) {
    throw std::invalid_argument("FeatureIndex::match: need k >= 1 and 0 <= ratio <= 1");
  }
  std::vector<int> source_ids;
  for (Eigen::Index c = 0; c < source.cols(); ++c) {
    if (source_valid.empty() || source_valid[static_cast<std::size_t>(c)]) {
      source_ids.push_back(static_cast<int>(c));
    }
  }
  Features queries(kFpfhBins, static_cast<Eigen::Index>(source_ids.size()));
  for (std::size_t s = 0; s < source_ids.size(); ++s) {
    queries.col(static_cast<Eigen::Index>(s)) = source.col(source_ids[s]);
  }
  const bool use_ratio = config.ratio > 0.f;
  const int k_search = use_ratio ? std::max(config.k, 2) : config.k;
  const FeatureNeighbors forward = knn(queries, k_search, config.checks, config.num_threads);

  // Mutual check: the k nearest (valid) source features of every target that was found.
  std::vector<int> target_slot(impl_->row_of.size(), -1);
  FeatureNeighbors backward;
  if (config.mutual) {
    std::vector<int> targets;
    for (Eigen::Index s = 0; s < forward.indices.cols(); ++s) {
      for (int j = 0; j < config.k; ++j) {
        const int t = forward.indices(j, s);
        if (t >= 0 && target_slot[static_cast<std::size_t>(t)] < 0) {
          target_slot[static_cast<std::size_t>(t)] = static_cast<int>(targets.size());
          targets.push_back(t);
        }
      }
    }
    Features target_features(kFpfhBins, static_cast<Eigen::Index>(targets.size()));
    for (std::size_t i = 0; i < targets.size(); ++i) {
      target_features.col(static_cast<Eigen::Index>(i)) =
          impl_->data.col(impl_->row_of[static_cast<std::size_t>(targets[i])]);
    }
    const FeatureIndex reverse(queries, {}, impl_->config);
    backward = reverse.knn(target_features, config.k, config.checks, config.num_threads);
  }

  Correspondences out;
  const float ratio2 = config.ratio * config.ratio;
  for (Eigen::Index s = 0; s < forward.indices.cols(); ++s) {
    // Fewer than two neighbours: nothing to compare against, the match stands.
    if (use_ratio && forward.indices(1, s) >= 0 &&
        !(forward.squared_distances(0, s) < ratio2 * forward.squared_distances(1, s))) {
      continue;
    }
    for (int j = 0; j < config.k; ++j) {
      const int t = forward.indices(j, s);
      if (t < 0) break;
      if (config.mutual) {
        const auto col = backward.indices.col(target_slot[static_cast<std::size_t>(t)]);
        if ((col.array() != static_cast<int>(s)).all()) continue;
      }
      out.push_back({source_ids[static_cast<std::size_t>(s)], t, forward.squared_distances(j, s)});
    }
  }
  return out;
}

}  // namespace adit::registration
