#pragma once
// One HTTP connection: transport only, as in Beast's advanced_server example. It reads
// a request with an explicit body limit and timeouts, hands the whole request to the
// Handler, queues the localize job on the compute pool (only once the body is fully
// received, so a slow client never holds a worker), writes the response, keeps alive.

#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <memory>
#include <optional>

#include "compute_pool.hpp"
#include "handler.hpp"
#include "http_types.hpp"
#include "metrics.hpp"

namespace adit::server {

namespace beast = boost::beast;
namespace net = boost::asio;
using tcp = net::ip::tcp;

struct TransportConfig {
  std::size_t body_limit = std::size_t{1} << 30;                         ///< bytes
  std::size_t header_limit = 16 * 1024;                                  ///< bytes
  std::chrono::milliseconds request_timeout{std::chrono::seconds(120)};  ///< body + response
  std::chrono::milliseconds idle_timeout{std::chrono::seconds(30)};      ///< waiting for a request
  /// After stop(), a request still being received or answered gets at most this long; then
  /// it is answered 503 (or dropped mid-write) so that a trickling client cannot hold the exit.
  std::chrono::milliseconds drain_timeout{std::chrono::seconds(10)};
};

/// What every session of a server shares; owned by the Server.
struct SessionContext {
  const Handler& handler;
  ComputePool& pool;
  Metrics& metrics;
  net::io_context& ioc;
  TransportConfig transport;
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket&& socket, const SessionContext& context);
  void start();
  /// Graceful stop: closes the connection now if it waits for a request, else after the
  /// response in progress, within the drain timeout. Thread-safe.
  void stop();
  /// Answers 503 (too many connections) and closes, reading nothing. Thread-safe.
  void refuse(const std::string& detail);

 private:
  enum class State { idle, reading_body, computing, writing, closed };
  using Clock = std::chrono::steady_clock;

  void do_read();
  void on_header(beast::error_code ec);
  void read_body();
  void on_body(beast::error_code ec);
  void dispatch();
  void send(Response response);
  void on_write(beast::error_code ec, bool close);
  void fail_body_too_large();  // 413 whether the header or the body crossed the limit
  void fail_early(http::status status, const std::string& detail);
  void linger();
  void drain();
  void close();
  void finish_request();
  void arm(Clock::time_point deadline);
  /// `d`, or less once stopping: what is left of the drain deadline.
  std::chrono::steady_clock::duration limit(std::chrono::milliseconds d) const;

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  const SessionContext& ctx_;
  std::optional<http::request_parser<RequestBody>> parser_;
  std::shared_ptr<Response> response_;
  std::shared_ptr<http::response<http::empty_body>> continue_;
  std::array<char, 65536> drain_{};
  State state_ = State::idle;
  bool stopping_ = false;
  bool counted_ = false;  ///< request_started() was called for the current request
  Clock::time_point started_;
  Clock::time_point drain_deadline_;  ///< set by stop()
  Clock::time_point deadline_;        ///< of the read or write in progress
  net::steady_timer timer_;           ///< fires at deadline_
  bool expired_ = false;              ///< timer_ fired: the operation was cancelled
};

}  // namespace adit::server
