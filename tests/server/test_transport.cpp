// The server's transport in process (Server, Listener, Session over real sockets) with
// a test double for localization: limits, timeouts, malformed and stalled clients,
// 503 on a full queue, concurrency, keep-alive and graceful stop.

#include <gtest/gtest.h>

#include <future>
#include <thread>

#include "fake_maps.hpp"
#include "http_client.hpp"
#include "server.hpp"

using namespace adit;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

class TransportTest : public ::testing::Test {
 protected:
  void start(std::size_t body_limit = 64 * 1024, std::size_t queue = 1) {
    maps_.add(test::fake_map("demo"));
    maps_.add(test::fake_map("slow", &gate_));
    server::ServerConfig config;
    config.io_threads = 2;
    config.workers = 1;
    config.queue = queue;
    config.transport.body_limit = body_limit;
    config.transport.request_timeout = 1000ms;
    config.transport.idle_timeout = 1500ms;
    config.handler.retry_after_s = 3;
    server_ = std::make_unique<server::Server>(maps_, config);
    port_ = server_->listen("127.0.0.1", 0).port();
    thread_ = std::thread([this] { server_->run(false); });
  }
  ~TransportTest() override {
    gate_.release();
    if (server_) server_->stop();
    if (thread_.joinable()) thread_.join();
  }
  int get_status(const std::string& target) {
    return test::http_request(port_, "GET", target).status;
  }
  test::HttpReply localize(const std::string& map, const std::string& scan) {
    return test::http_request(port_, "POST", "/v1/maps/" + map + "/localize", scan,
                              "application/octet-stream");
  }
  std::string raw_header(const std::string& target, std::size_t content_length) {
    return "POST " + target +
           " HTTP/1.1\r\nHost: t\r\nContent-Type: application/octet-stream\r\n"
           "Content-Length: " +
           std::to_string(content_length) + "\r\n\r\n";
  }

  test::Gate gate_;
  server::MapRegistry maps_;
  std::unique_ptr<server::Server> server_;
  std::thread thread_;
  unsigned short port_ = 0;
};

}  // namespace

TEST_F(TransportTest, AnswersOverRealSockets) {
  start();
  EXPECT_EQ(get_status("/healthz"), 200);
  const auto r = localize("demo", test::xyz_scan(30, 5.0));
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_NEAR(r.json()["pose_map"]["position"][0].get<double>(), 6.45, 1e-6);
  EXPECT_EQ(r.header("x-adit-map-version"), "sha256:aaaaaaaademo");
}

TEST_F(TransportTest, OversizedBodyGets413AndServerGoesOn) {
  start(4096);
  // Declared too large: refused from the header alone.
  test::RawConnection c(port_);
  c.send(raw_header("/v1/maps/demo/localize", 1 << 20) + std::string(1000, '1'));
  const std::string raw = c.read_all(3000ms);
  EXPECT_EQ(test::status_of(raw), 413) << raw;
  EXPECT_NE(raw.find("application/problem+json"), std::string::npos);
  EXPECT_NE(raw.find("4096 bytes"), std::string::npos);
  // Chunked, growing past the limit while streaming.
  test::RawConnection k(port_);
  std::string chunked =
      "POST /v1/maps/demo/localize HTTP/1.1\r\nHost: t\r\nTransfer-Encoding: chunked\r\n\r\n";
  for (int i = 0; i < 6; ++i) chunked += "400\r\n" + std::string(1024, '2') + "\r\n";
  k.send(chunked);
  EXPECT_EQ(test::status_of(k.read_all(3000ms)), 413);
  // Just under the limit is fine (and localizes).
  const std::string scan = test::xyz_scan(200);
  ASSERT_LT(scan.size(), 4096u);
  EXPECT_EQ(localize("demo", scan).status, 200);
}

TEST_F(TransportTest, TruncatedBodyThenCloseLeavesServerAnswering) {
  start();
  {
    test::RawConnection c(port_);
    c.send(raw_header("/v1/maps/demo/localize", 5000) + test::xyz_scan(10));
    c.close();
  }
  EXPECT_EQ(localize("demo", test::xyz_scan(12)).status, 200);
  EXPECT_EQ(get_status("/readyz"), 200);
}

TEST_F(TransportTest, StalledClientIsDroppedWhileOthersAreServed) {
  start();
  test::RawConnection stalled(port_);
  stalled.send(raw_header("/v1/maps/demo/localize", 5000) + "1 2 3\n");
  // While it stalls, others are answered, including localization (the worker is free:
  // no job is queued before the body is complete).
  EXPECT_EQ(localize("demo", test::xyz_scan(12)).status, 200);
  EXPECT_EQ(get_status("/healthz"), 200);
  // The request timeout (1 s) answers the stalled connection 408 and closes it.
  const std::string raw = stalled.read_all(5000ms);
  EXPECT_EQ(test::status_of(raw), 408) << raw;
  EXPECT_NE(raw.find("Connection: close"), std::string::npos) << raw;
  EXPECT_EQ(get_status("/healthz"), 200);
  // An idle keep-alive connection that never sends a request is closed without an answer
  // (1.5 s); one that stops inside its header is told 408.
  test::RawConnection idle(port_);
  test::RawConnection partial(port_);
  partial.send("GET /healthz HTTP/1.1\r\nHo");
  EXPECT_EQ(idle.read_all(6000ms), "");
  EXPECT_EQ(test::status_of(partial.read_all(6000ms)), 408);
}

TEST_F(TransportTest, MalformedHttpGets400) {
  start();
  test::RawConnection c(port_);
  c.send("THIS IS NOT HTTP\r\n\r\n");
  EXPECT_EQ(test::status_of(c.read_all(3000ms)), 400);
  test::RawConnection d(port_);
  d.send("POST /v1/maps/demo/localize HTTP/1.1\r\nHost: t\r\nContent-Length: abc\r\n\r\n");
  EXPECT_EQ(test::status_of(d.read_all(3000ms)), 400);
  EXPECT_EQ(get_status("/healthz"), 200);
}

TEST_F(TransportTest, BodiesFramedByAnythingButChunkedOrLengthGet400AndClose) {
  // RFC 9112 §6.3: otherwise the body's bytes would be read as the next pipelined request.
  start();
  const std::string smuggled = "GET /v1/maps HTTP/1.1\r\nHost: t\r\n\r\n";
  for (const char* te : {"gzip", "identity", "chunked, gzip", "gzip, chunked",
                         "chunked\r\n"
                         "Transfer-Encoding: chunked"}) {
    test::RawConnection c(port_);
    c.send(std::string("POST /v1/maps/demo/localize HTTP/1.1\r\nHost: t\r\nTransfer-Encoding: ") +
           te + "\r\n\r\n" + smuggled);
    const std::string raw = c.read_all(3000ms);
    EXPECT_EQ(test::status_of(raw), 400) << te << ": " << raw;
    EXPECT_EQ(raw.find("HTTP/1.1", 5), std::string::npos) << te << ": a second answer: " << raw;
    EXPECT_NE(raw.find("Connection: close"), std::string::npos) << te << ": " << raw;
  }
  test::RawConnection both(port_);
  both.send(
      "POST /v1/maps/demo/localize HTTP/1.1\r\nHost: t\r\nContent-Length: 5\r\n"
      "Transfer-Encoding: chunked\r\n\r\n0\r\n\r\n" +
      smuggled);
  const std::string raw = both.read_all(3000ms);
  EXPECT_EQ(test::status_of(raw), 400) << raw;
  EXPECT_EQ(raw.find("HTTP/1.1", 5), std::string::npos) << raw;
}

TEST_F(TransportTest, UploadsThatCanOnlyFailAreRefusedFromTheirHeader) {
  // No body follows: an answer that waited for it would come only at the request timeout.
  start();
  const auto header_only = [&](const std::string& target, const std::string& type) {
    test::RawConnection c(port_);
    c.send("POST " + target + " HTTP/1.1\r\nHost: t\r\nContent-Type: " + type +
           "\r\nContent-Length: 60000\r\n\r\n");
    const std::string raw = c.read_all(3000ms);
    EXPECT_NE(raw.find("Connection: close"), std::string::npos) << raw;
    return test::status_of(raw);
  };
  EXPECT_EQ(header_only("/v1/maps/demo/localize", "text/plain"), 415);
  EXPECT_EQ(header_only("/v1/maps/nowhere/localize", "application/octet-stream"), 404);
  EXPECT_EQ(get_status("/healthz"), 200);
}

TEST_F(TransportTest, HeadIsGetWithoutTheBody) {
  start();
  const auto get = test::http_request(port_, "GET", "/v1/maps");
  ASSERT_EQ(get.status, 200);
  test::RawConnection c(port_);
  c.send(
      "HEAD /v1/maps HTTP/1.1\r\nHost: t\r\n\r\n"
      "GET /healthz HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n");
  const std::string raw = c.read_all(3000ms);
  EXPECT_EQ(test::status_of(raw), 200) << raw;
  EXPECT_NE(raw.find("Content-Length: " + std::to_string(get.body.size()) + "\r\n"),
            std::string::npos)
      << raw;
  // No body after the HEAD answer: the next bytes are the next answer's status line.
  const auto end = raw.find("\r\n\r\n");
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(raw.compare(end + 4, 9, "HTTP/1.1 "), 0) << raw;
  EXPECT_EQ(test::status_of(raw.substr(end + 4)), 200) << raw;
}

TEST_F(TransportTest, Http11WithoutHostGets400) {
  start();
  test::RawConnection c(port_);
  c.send("GET /healthz HTTP/1.1\r\n\r\n");
  EXPECT_EQ(test::status_of(c.read_all(3000ms)), 400);
  test::RawConnection old(port_);
  old.send("GET /healthz HTTP/1.0\r\n\r\n");
  EXPECT_EQ(test::status_of(old.read_all(3000ms)), 200);
}

TEST_F(TransportTest, KeepAliveServesSeveralRequestsOnOneConnection) {
  start();
  test::RawConnection c(port_);
  const std::string scan = test::xyz_scan(11);
  c.send("GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n" +
         raw_header("/v1/maps/demo/localize", scan.size()) + scan +
         "GET /v1/maps HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n");
  const std::string raw = c.read_all(5000ms);
  std::size_t count = 0;
  for (std::size_t p = raw.find("HTTP/1.1 200 OK"); p != std::string::npos;
       p = raw.find("HTTP/1.1 200 OK", p + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 3u) << raw;
}

TEST_F(TransportTest, FullQueueGets503WithRetryAfter) {
  start(64 * 1024, 1);
  auto first = std::async(std::launch::async, [&] { return localize("slow", test::xyz_scan(12)); });
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (gate_.waiting.load() < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(gate_.waiting.load(), 1);  // the only worker is busy
  auto second =
      std::async(std::launch::async, [&] { return localize("slow", test::xyz_scan(13)); });
  std::string metrics;
  while (std::chrono::steady_clock::now() < deadline) {
    metrics = test::http_request(port_, "GET", "/metrics").body;
    if (metrics.find("adit_compute_queue_length 1") != std::string::npos) break;
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_NE(metrics.find("adit_compute_queue_length 1"), std::string::npos) << metrics;
  const auto third = localize("demo", test::xyz_scan(14));
  EXPECT_EQ(third.status, 503);
  EXPECT_EQ(third.header("retry-after"), "3");
  EXPECT_EQ(third.json()["map"], "demo");
  // Told from the header, before the body is sent.
  test::RawConnection header_only(port_);
  header_only.send(raw_header("/v1/maps/demo/localize", 60000));
  EXPECT_EQ(test::status_of(header_only.read_all(3000ms)), 503);
  // Health and metadata do not need the pool.
  EXPECT_EQ(get_status("/v1/maps/demo"), 200);
  gate_.release();
  EXPECT_EQ(first.get().status, 200);
  EXPECT_EQ(second.get().status, 200);
  const std::string after = test::http_request(port_, "GET", "/metrics").body;
  EXPECT_NE(after.find("adit_http_requests_total{status=\"503\"} 2"), std::string::npos) << after;
  EXPECT_NE(after.find("stage=\"registration\""), std::string::npos);
}

TEST_F(TransportTest, ConcurrentRequestsGetTheirOwnAnswers) {
  start(64 * 1024, 16);
  const auto strip = [](json j) {
    j.erase("timing_ms");
    return j;
  };
  std::vector<json> sequential;
  for (int i = 0; i < 8; ++i) {
    sequential.push_back(strip(localize("demo", test::xyz_scan(10 + i, 10.0 * i)).json()));
  }
  std::vector<std::future<test::HttpReply>> futures;
  for (int i = 0; i < 8; ++i) {
    futures.push_back(std::async(
        std::launch::async, [&, i] { return localize("demo", test::xyz_scan(10 + i, 10.0 * i)); }));
  }
  for (int i = 0; i < 8; ++i) {
    const auto r = futures[static_cast<std::size_t>(i)].get();
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(strip(r.json()), sequential[static_cast<std::size_t>(i)]) << "request " << i;
  }
}

TEST_F(TransportTest, StopFinishesInFlightRequests) {
  start();
  auto inflight =
      std::async(std::launch::async, [&] { return localize("slow", test::xyz_scan(12)); });
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (gate_.waiting.load() < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(gate_.waiting.load(), 1);
  test::RawConnection idle(port_);  // connected, no request: closed by the stop
  server_->stop();
  EXPECT_TRUE(idle.closed_by_peer(3000ms));
  gate_.release();
  const auto r = inflight.get();
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.header("connection"), "close");
  thread_.join();  // run() returns once the in-flight request is answered
  EXPECT_THROW(test::http_request(port_, "GET", "/healthz"), boost::system::system_error);
}
