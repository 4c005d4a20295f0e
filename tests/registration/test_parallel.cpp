// parallel_chunks: every chunk once, whatever the thread count; a chunk's exception reaches
// the caller; concurrent callers share the workers safely.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "adit/registration/parallel.hpp"

namespace adit::registration::detail {
namespace {

TEST(Parallel, RunsEveryChunkOnceForAnyThreadCount) {
  for (const int threads : {-1, 0, 1, 2, 3, 7, 200}) {
    std::vector<int> runs(101, 0);
    parallel_chunks(static_cast<int>(runs.size()), threads, [&](int c) { ++runs[c]; });
    for (const int r : runs) EXPECT_EQ(r, 1) << "threads " << threads;
  }
  int calls = 0;
  parallel_chunks(0, 2, [&](int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(Parallel, OneThreadRunsInOrderOnTheCaller) {
  std::vector<int> order;
  const auto caller = std::this_thread::get_id();
  parallel_chunks(5, 1, [&](int c) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(c);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(Parallel, AChunksExceptionReachesTheCaller) {
  EXPECT_THROW(parallel_chunks(16, 2,
                               [](int c) {
                                 if (c == 9) throw std::runtime_error("chunk 9");
                               }),
               std::runtime_error);
  // The workers are still there for the next call.
  std::atomic<int> sum{0};
  parallel_chunks(10, 2, [&](int c) { sum += c; });
  EXPECT_EQ(sum.load(), 45);
}

TEST(Parallel, ConcurrentCallersEachGetAllTheirChunks) {
  std::vector<std::thread> callers;
  std::vector<long> sums(4, 0);
  for (int t = 0; t < 4; ++t)
    callers.emplace_back([&, t] {
      for (int rep = 0; rep < 50; ++rep) {
        std::vector<long> part(64, 0);
        parallel_chunks(64, 2, [&](int c) { part[c] = c; });
        for (const long v : part) sums[t] += v;
      }
    });
  for (auto& c : callers) c.join();
  for (const long s : sums) EXPECT_EQ(s, 50L * 63 * 64 / 2);
}

}  // namespace
}  // namespace adit::registration::detail
