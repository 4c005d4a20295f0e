#pragma once
// A bounded pool of compute threads: N workers and a queue of at most Q waiting jobs.
// try_submit refuses (returns false) instead of growing the queue, so the server can
// answer 503 rather than pile up work. shutdown() runs every queued job, then joins.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace adit::server {

class Metrics;

class ComputePool {
 public:
  /// `metrics` (may be null) gets the queue length and busy workers after each change.
  ComputePool(int workers, std::size_t queue_capacity, Metrics* metrics = nullptr);
  ~ComputePool();
  ComputePool(const ComputePool&) = delete;
  ComputePool& operator=(const ComputePool&) = delete;

  /// Queues `job`; false when Q jobs are already waiting or the pool is shut down.
  /// A job must not throw (exceptions are caught and dropped, never escape a worker).
  bool try_submit(std::function<void()> job);

  /// Stops taking jobs, finishes the queued and running ones, joins the workers.
  void shutdown();

  std::size_t queued() const;
  int busy() const;
  /// Whether try_submit would take a job now (a header-time check: the answer can change).
  bool has_room() const;
  std::size_t capacity() const { return capacity_; }

 private:
  void run();
  void publish_locked() const;

  const std::size_t capacity_;
  Metrics* metrics_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  int busy_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace adit::server
