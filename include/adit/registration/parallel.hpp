#pragma once
// Runs fn(chunk) for chunk in [0, chunks) on up to `threads` std::threads. Callers give each
// chunk its own output slot and reduce in chunk order, so results never depend on `threads`.

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace adit::registration::detail {

template <typename Fn>
void parallel_chunks(int chunks, int threads, Fn&& fn) {
  threads = std::clamp(threads, 1, std::max(chunks, 1));
  if (threads == 1) {
    for (int c = 0; c < chunks; ++c) fn(c);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      try {
        for (int c = t; c < chunks; c += threads) fn(c);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace adit::registration::detail
