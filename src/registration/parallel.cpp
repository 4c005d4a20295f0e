#include "adit/registration/parallel.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <memory>
#include <mutex>

namespace adit::registration::detail {
namespace {

constexpr int kMaxArena = 64;

// One arena per concurrency, made on first use and kept: making one costs as much as
// starting threads. TBB's arenas are safe to enter from any number of threads at once.
tbb::task_arena& arena(int threads) {
  static std::array<std::once_flag, kMaxArena + 1> made;
  static std::array<std::unique_ptr<tbb::task_arena>, kMaxArena + 1> arenas;
  const auto i = static_cast<std::size_t>(std::min(threads, kMaxArena));
  std::call_once(made[i],
                 [&] { arenas[i] = std::make_unique<tbb::task_arena>(static_cast<int>(i)); });
  return *arenas[i];
}

}  // namespace

void parallel_chunks(int chunks, int threads, const std::function<void(int)>& fn) {
  threads = std::clamp(threads, 1, std::max(chunks, 1));
  if (threads == 1) {
    for (int c = 0; c < chunks; ++c) fn(c);
    return;
  }
  arena(threads).execute([&] {
    tbb::parallel_for(
        0, chunks, [&](int c) { fn(c); }, tbb::simple_partitioner());
  });
}

}  // namespace adit::registration::detail
