#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "compute_pool.hpp"
#include "fake_maps.hpp"
#include "metrics.hpp"

using adit::server::ComputePool;

namespace {

void wait_for(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(done());
}

}  // namespace

TEST(ComputePool, BoundsTheQueueAndRunsEverythingAccepted) {
  adit::server::Metrics metrics;
  adit::test::Gate gate;
  std::atomic<int> ran{0};
  ComputePool pool(2, 3, &metrics);
  const auto job = [&] {
    gate.wait();
    ++ran;
  };
  // Two workers take two jobs; three more may wait; the sixth is refused.
  for (int i = 0; i < 2; ++i) ASSERT_TRUE(pool.try_submit(job));
  wait_for([&] { return gate.waiting.load() == 2; });
  EXPECT_EQ(pool.busy(), 2);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(pool.try_submit(job));
  EXPECT_EQ(pool.queued(), 3u);
  EXPECT_FALSE(pool.try_submit(job));
  EXPECT_NE(metrics.render().find("adit_compute_queue_length 3"), std::string::npos);
  gate.release();
  wait_for([&] { return ran.load() == 5; });
  EXPECT_EQ(pool.queued(), 0u);
  EXPECT_TRUE(pool.try_submit(job));  // room again
  pool.shutdown();
  EXPECT_EQ(ran.load(), 6);
  EXPECT_FALSE(pool.try_submit(job));  // shut down
}

TEST(ComputePool, ZeroQueueStillUsesIdleWorkers) {
  adit::test::Gate gate;
  ComputePool pool(1, 0);
  ASSERT_TRUE(pool.try_submit([&] { gate.wait(); }));
  wait_for([&] { return gate.waiting.load() == 1; });
  EXPECT_FALSE(pool.try_submit([] {}));
  gate.release();
}

TEST(ComputePool, ShutdownFinishesQueuedJobsAndSurvivesThrowingJobs) {
  std::atomic<int> ran{0};
  {
    ComputePool pool(1, 10);
    ASSERT_TRUE(pool.try_submit([] { throw std::runtime_error("job failure"); }));
    for (int i = 0; i < 10; ++i) {
      ASSERT_TRUE(pool.try_submit([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ++ran;
      }));
    }
  }  // destructor = shutdown
  EXPECT_EQ(ran.load(), 10);
}

TEST(Metrics, PrometheusText) {
  adit::server::Metrics m;
  m.record_request(200, 0.003);
  m.record_request(200, 0.2);
  m.record_request(404, 0.0001);
  m.record_stage("features", 0.04);
  m.request_started();
  const std::string text = m.render();
  EXPECT_NE(text.find("adit_http_requests_total{status=\"200\"} 2"), std::string::npos);
  EXPECT_NE(text.find("adit_http_requests_total{status=\"404\"} 1"), std::string::npos);
  EXPECT_NE(text.find("adit_http_request_duration_seconds_bucket{le=\"0.005\"} 2"),
            std::string::npos);
  EXPECT_NE(text.find("adit_http_request_duration_seconds_bucket{le=\"+Inf\"} 3"),
            std::string::npos);
  EXPECT_NE(
      text.find("adit_localize_stage_duration_seconds_bucket{stage=\"features\",le=\"0.05\"} 1"),
      std::string::npos);
  EXPECT_NE(text.find("adit_localize_stage_duration_seconds_count{stage=\"features\"} 1"),
            std::string::npos);
  EXPECT_NE(text.find("adit_http_requests_in_flight 1"), std::string::npos);
  EXPECT_EQ(m.requests_with_status(200), 2u);
}
