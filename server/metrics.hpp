#pragma once
// Server metrics in the Prometheus text format (version 0.0.4): requests by status,
// latency histograms (whole requests and per localization stage), requests in flight
// and the compute queue's length. Thread-safe; one instance per server.

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace adit::server {

class Metrics {
 public:
  /// Histogram bucket upper bounds, seconds.
  static constexpr std::array<double, 14> kBuckets{0.001, 0.005, 0.01, 0.025, 0.05, 0.1,  0.25,
                                                   0.5,   1.0,   2.5,  5.0,   10.0, 30.0, 120.0};

  void record_request(int status, double seconds);
  void record_stage(const std::string& stage, double seconds);
  void request_started() { in_flight_.fetch_add(1); }
  void request_finished() { in_flight_.fetch_sub(1); }
  void set_queue(std::size_t queued, std::size_t capacity, int busy_workers);
  void set_maps_loaded(std::size_t n) { maps_loaded_.store(n); }

  std::int64_t in_flight() const { return in_flight_.load(); }
  std::uint64_t requests_with_status(int status) const;

  /// The whole exposition text.
  std::string render() const;

 private:
  struct Histogram {
    std::array<std::uint64_t, kBuckets.size()> counts{};  // non-cumulative
    std::uint64_t count = 0;
    double sum = 0;
    void add(double v);
  };
  mutable std::mutex mutex_;
  std::map<int, std::uint64_t> by_status_;
  Histogram request_latency_;
  std::map<std::string, Histogram> stages_;
  std::atomic<std::int64_t> in_flight_{0};
  std::atomic<std::size_t> queued_{0};
  std::atomic<std::size_t> capacity_{0};
  std::atomic<int> busy_{0};
  std::atomic<std::size_t> maps_loaded_{0};
};

}  // namespace adit::server
