#pragma once
// FLANN 1.9 with reproducible randomized kd-trees. Its KDTreeIndex shuffles each tree's
// points with a std::mt19937 seeded from std::random_device and picks split dimensions with
// std::rand; neither is reachable through its API. While its headers compile here, a
// device that draws from a seeded sequence stands in for std::random_device, and
// SeededTrees seeds std::rand. Its leaves also keep an uninitialised split value, which its
// serialisation writes out: zero_leaf_values clears them. Together the same descriptors and
// seed give the same bytes (a map package packed twice is byte-identical). Include this
// instead of <flann/flann.hpp>, in one file only.

#include <cstdint>
#include <cstdlib>
#include <random>
#include <type_traits>

namespace adit::registration::detail {
/// The sequence the stand-in device draws from on this thread.
inline thread_local std::mt19937 flann_seed_sequence{1u};

/// Seeds the trees built on this thread while it lives. std::rand's state is the process's:
/// two threads building approximate indices at once may still interleave their draws.
struct SeededTrees {
  explicit SeededTrees(std::uint32_t seed) {
    flann_seed_sequence.seed(seed);
    std::srand(seed);
  }
};
}  // namespace adit::registration::detail

namespace std {
struct adit_seeded_random_device {
  using result_type = unsigned int;
  result_type operator()() { return adit::registration::detail::flann_seed_sequence(); }
};
}  // namespace std

#define random_device adit_seeded_random_device
#include <flann/flann.hpp>
#undef random_device

namespace adit::registration::detail {

// Walks an index the way its serialisation does and zeroes each leaf's split value: a node
// writes its split dimension, its split value, then whether it is a leaf.
class LeafValueZeroer : public flann::serialization::OutputArchive<LeafValueZeroer> {
 public:
  template <typename T>
  void save(const T& value) {
    if constexpr (std::is_same_v<T, bool>)
      if (value && split_value_) *split_value_ = 0.f;
    split_value_ = nullptr;
    if constexpr (std::is_same_v<T, float>) split_value_ = const_cast<float*>(&value);
  }
  template <typename T>
  void save_binary(T*, std::size_t) {
    split_value_ = nullptr;
  }

 private:
  float* split_value_ = nullptr;
};

template <typename Index>
void zero_leaf_values(Index& index) {
  LeafValueZeroer walker;
  index.serialize(walker);
}

}  // namespace adit::registration::detail
