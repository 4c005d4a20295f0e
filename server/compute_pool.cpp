#include "compute_pool.hpp"

#include <stdexcept>

#include "metrics.hpp"

namespace adit::server {

ComputePool::ComputePool(int workers, std::size_t queue_capacity, Metrics* metrics)
    : capacity_(queue_capacity), metrics_(metrics) {
  if (workers < 1) throw std::invalid_argument("compute pool needs at least one worker");
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { run(); });
  std::lock_guard lock(mutex_);
  publish_locked();
}

ComputePool::~ComputePool() {
  shutdown();
}

bool ComputePool::try_submit(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return false;
    // A job may wait only when every worker is busy; idle workers take it at once.
    const auto idle = static_cast<std::size_t>(threads_.size()) - static_cast<std::size_t>(busy_);
    if (jobs_.size() >= capacity_ + idle) return false;
    jobs_.push_back(std::move(job));
    publish_locked();
  }
  cv_.notify_one();
  return true;
}

bool ComputePool::has_room() const {
  std::lock_guard lock(mutex_);
  const auto idle = static_cast<std::size_t>(threads_.size()) - static_cast<std::size_t>(busy_);
  return !stopping_ && jobs_.size() < capacity_ + idle;
}

void ComputePool::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  std::lock_guard lock(mutex_);
  threads_.clear();
}

std::size_t ComputePool::queued() const {
  std::lock_guard lock(mutex_);
  return jobs_.size();
}

int ComputePool::busy() const {
  std::lock_guard lock(mutex_);
  return busy_;
}

void ComputePool::publish_locked() const {
  if (metrics_ != nullptr) metrics_->set_queue(jobs_.size(), capacity_, busy_);
}

void ComputePool::run() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping and drained
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++busy_;
      publish_locked();
    }
    try {
      job();
    } catch (...) {  // jobs report their own errors; a worker must survive anything
    }
    std::lock_guard lock(mutex_);
    --busy_;
    publish_locked();
  }
}

}  // namespace adit::server
