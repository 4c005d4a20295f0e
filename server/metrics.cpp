#include "metrics.hpp"

#include <sstream>

namespace adit::server {
namespace {

void write_histogram(std::ostringstream& out, const std::string& name, const std::string& labels,
                     const auto& h) {
  std::uint64_t cumulative = 0;
  const std::string sep = labels.empty() ? "" : ",";
  for (std::size_t i = 0; i < Metrics::kBuckets.size(); ++i) {
    cumulative += h.counts[i];
    out << name << "_bucket{" << labels << sep << "le=\"" << Metrics::kBuckets[i] << "\"} "
        << cumulative << '\n';
  }
  out << name << "_bucket{" << labels << sep << "le=\"+Inf\"} " << h.count << '\n';
  const std::string braces = labels.empty() ? "" : "{" + labels + "}";
  out << name << "_sum" << braces << ' ' << h.sum << '\n';
  out << name << "_count" << braces << ' ' << h.count << '\n';
}

}  // namespace

void Metrics::Histogram::add(double v) {
  for (std::size_t i = 0; i < kBuckets.size(); ++i) {
    if (v <= kBuckets[i]) {
      ++counts[i];
      break;
    }
  }
  ++count;
  sum += v;
}

void Metrics::record_request(int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++by_status_[status];
  request_latency_.add(seconds);
}

void Metrics::record_stage(const std::string& stage, double seconds) {
  std::lock_guard lock(mutex_);
  stages_[stage].add(seconds);
}

void Metrics::set_queue(std::size_t queued, std::size_t capacity, int busy_workers) {
  queued_.store(queued);
  capacity_.store(capacity);
  busy_.store(busy_workers);
}

std::uint64_t Metrics::requests_with_status(int status) const {
  std::lock_guard lock(mutex_);
  const auto it = by_status_.find(status);
  return it == by_status_.end() ? 0 : it->second;
}

std::string Metrics::render() const {
  std::ostringstream out;
  std::lock_guard lock(mutex_);
  out << "# HELP adit_http_requests_total HTTP responses sent, by status code.\n"
      << "# TYPE adit_http_requests_total counter\n";
  for (const auto& [status, n] : by_status_) {
    out << "adit_http_requests_total{status=\"" << status << "\"} " << n << '\n';
  }
  out << "# HELP adit_http_request_duration_seconds Time from a request's last byte to its "
         "response's last byte.\n"
      << "# TYPE adit_http_request_duration_seconds histogram\n";
  write_histogram(out, "adit_http_request_duration_seconds", "", request_latency_);
  out << "# HELP adit_localize_stage_duration_seconds Localization time per stage.\n"
      << "# TYPE adit_localize_stage_duration_seconds histogram\n";
  for (const auto& [stage, h] : stages_) {
    write_histogram(out, "adit_localize_stage_duration_seconds", "stage=\"" + stage + "\"", h);
  }
  out << "# HELP adit_http_requests_in_flight Requests received and not yet answered.\n"
      << "# TYPE adit_http_requests_in_flight gauge\n"
      << "adit_http_requests_in_flight " << in_flight_.load() << '\n'
      << "# HELP adit_compute_queue_length Localize jobs waiting for a worker.\n"
      << "# TYPE adit_compute_queue_length gauge\n"
      << "adit_compute_queue_length " << queued_.load() << '\n'
      << "# HELP adit_compute_queue_capacity Jobs that may wait before requests get 503.\n"
      << "# TYPE adit_compute_queue_capacity gauge\n"
      << "adit_compute_queue_capacity " << capacity_.load() << '\n'
      << "# HELP adit_compute_workers_busy Workers running a localize job.\n"
      << "# TYPE adit_compute_workers_busy gauge\n"
      << "adit_compute_workers_busy " << busy_.load() << '\n'
      << "# HELP adit_maps_loaded Map packages loaded.\n"
      << "# TYPE adit_maps_loaded gauge\n"
      << "adit_maps_loaded " << maps_loaded_.load() << '\n';
  return out.str();
}

}  // namespace adit::server
