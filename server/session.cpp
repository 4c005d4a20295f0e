#include "session.hpp"

#include <algorithm>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>

#include "problem.hpp"

namespace adit::server {
namespace {

bool closed_by_peer(const beast::error_code& ec) {
  return ec == http::error::end_of_stream || ec == http::error::partial_message ||
         ec == net::error::eof || ec == net::error::connection_reset ||
         ec == net::error::operation_aborted || ec == beast::error::timeout ||
         ec == net::error::broken_pipe || ec == net::error::bad_descriptor;
}

}  // namespace

Session::Session(tcp::socket&& socket, const SessionContext& context)
    : stream_(std::move(socket)), ctx_(context), timer_(stream_.get_executor()) {}

void Session::start() {
  net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->do_read(); });
}

void Session::stop() {
  net::post(stream_.get_executor(), [self = shared_from_this()] {
    if (self->stopping_) return;
    self->stopping_ = true;
    self->drain_deadline_ = Clock::now() + self->ctx_.transport.drain_timeout;
    if (self->state_ == State::idle) return self->close();
    // A body or a response still in transfer at the deadline is cut off (the body answered
    // 503); a computing job's answer is written within what is left of it.
    if (self->state_ == State::reading_body || self->state_ == State::writing)
      self->arm(std::min(self->deadline_, self->drain_deadline_));
  });
}

// The current read's or write's deadline on the session's own timer: the stream's own
// expiry would close the socket, and a timed-out client is told 408 (or 503) first.
void Session::arm(Clock::time_point deadline) {
  deadline_ = deadline;
  expired_ = false;
  timer_.expires_at(deadline);
  timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (ec || self->state_ == State::closed) return;
    self->expired_ = true;
    self->stream_.cancel();
  });
}

void Session::refuse(const std::string& detail) {
  net::dispatch(stream_.get_executor(), [self = shared_from_this(), detail] {
    self->stopping_ = true;
    self->drain_deadline_ = Clock::now() + std::chrono::seconds(2);
    Response res = problem_response(http::status::service_unavailable, detail, "", 11, false);
    res.set(http::field::retry_after, "1");
    self->send(std::move(res));
  });
}

std::chrono::steady_clock::duration Session::limit(std::chrono::milliseconds d) const {
  if (!stopping_) return d;
  // What is left of the drain deadline, but a last answer gets a second to be written.
  const Clock::duration floor = std::min<Clock::duration>(d, std::chrono::seconds(1));
  return std::clamp<Clock::duration>(drain_deadline_ - Clock::now(), floor, d);
}

void Session::do_read() {
  if (stopping_) return close();
  state_ = State::idle;
  parser_.emplace();
  parser_->body_limit(ctx_.transport.body_limit);
  parser_->header_limit(static_cast<std::uint32_t>(ctx_.transport.header_limit));
  arm(Clock::now() + ctx_.transport.idle_timeout);
  http::async_read_header(
      stream_, buffer_, *parser_,
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
}

void Session::on_header(beast::error_code ec) {
  if (state_ == State::closed) return;
  if (ec) {
    if (ec == http::error::body_limit) return fail_body_too_large();
    if (ec == http::error::header_limit) {
      return fail_early(http::status::request_header_fields_too_large,
                        "the request header is larger than " +
                            std::to_string(ctx_.transport.header_limit) + " bytes");
    }
    if (expired_ && parser_->got_some())
      return fail_early(http::status::request_timeout,
                        "the request header did not arrive within the idle timeout");
    if (closed_by_peer(ec)) return close();  // idle keep-alive timeout (expired_) included
    return fail_early(http::status::bad_request, "malformed HTTP request: " + ec.message());
  }
  state_ = State::reading_body;
  started_ = Clock::now();
  ctx_.metrics.request_started();
  counted_ = true;
  arm(Clock::now() + limit(ctx_.transport.request_timeout));
  const auto& header = parser_->get();
  if (auto denied = ctx_.handler.check_header(
          header, ComputeRoom{ctx_.pool.has_room(), ctx_.pool.capacity()})) {
    denied->keep_alive(false);  // the body stays unread
    return send(std::move(*denied));
  }
  if (beast::iequals(header[http::field::expect], "100-continue")) {
    continue_ = std::make_shared<http::response<http::empty_body>>(http::status::continue_,
                                                                   header.version());
    return http::async_write(stream_, *continue_,
                             [self = shared_from_this()](beast::error_code wec, std::size_t) {
                               if (wec) return self->close();
                               self->read_body();
                             });
  }
  read_body();
}

void Session::fail_body_too_large() {
  fail_early(http::status::payload_too_large,
             "the request body is larger than this server's limit of " +
                 std::to_string(ctx_.transport.body_limit) + " bytes");
}

void Session::read_body() {
  http::async_read(
      stream_, buffer_, *parser_,
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_body(ec); });
}

void Session::on_body(beast::error_code ec) {
  if (state_ == State::closed) return;
  if (ec) {
    if (ec == http::error::body_limit) return fail_body_too_large();
    if (expired_ && stopping_)
      return fail_early(http::status::service_unavailable,
                        "the server is shutting down and the request body had not arrived "
                        "within its drain timeout; send it again");
    if (expired_)  // stalled: told why, then closed
      return fail_early(http::status::request_timeout,
                        "the request body did not arrive within the request timeout");
    if (closed_by_peer(ec)) return close();  // gone mid-body
    return fail_early(http::status::bad_request, "malformed HTTP request body: " + ec.message());
  }
  dispatch();
}

void Session::dispatch() {
  Routed routed = ctx_.handler.route(parser_->release());
  if (routed.response) return send(std::move(*routed.response));
  state_ = State::computing;
  timer_.cancel();  // the job has its own budget (timeout_ms)
  auto self = shared_from_this();
  auto guard = net::make_work_guard(ctx_.ioc);  // keeps run() alive until the answer is posted
  const bool queued = ctx_.pool.try_submit([self, job = routed.job, guard]() mutable {
    Response res = job();
    net::post(self->stream_.get_executor(),
              [self, res = std::move(res)]() mutable { self->send(std::move(res)); });
    guard.reset();
  });
  if (!queued) send(ctx_.handler.busy(routed, ctx_.pool.capacity()));
}

void Session::send(Response response) {
  if (state_ == State::closed) return finish_request();
  state_ = State::writing;
  if (stopping_) response.keep_alive(false);
  response_ = std::make_shared<Response>(std::move(response));
  // A stopping server gives it what is left of its drain (at least a second).
  arm(Clock::now() + limit(ctx_.transport.request_timeout));
  const bool close_after = response_->need_eof();
  http::async_write(stream_, *response_,
                    [self = shared_from_this(), close_after](beast::error_code ec, std::size_t) {
                      self->on_write(ec, close_after);
                    });
}

void Session::on_write(beast::error_code ec, bool close_after) {
  const int status = static_cast<int>(response_->result_int());
  const double seconds = std::chrono::duration<double>(Clock::now() - started_).count();
  ctx_.metrics.record_request(status, counted_ ? seconds : 0.0);
  finish_request();
  response_.reset();
  if (ec) return close();
  if (close_after || stopping_) return linger();
  do_read();
}

void Session::fail_early(http::status status, const std::string& detail) {
  if (!counted_) {
    started_ = Clock::now();
    ctx_.metrics.request_started();
    counted_ = true;
  }
  const unsigned version = parser_ && parser_->is_header_done() ? parser_->get().version() : 11;
  const std::string target =
      parser_ && parser_->is_header_done() ? std::string(parser_->get().target()) : "";
  send(problem_response(status, detail, target.substr(0, target.find('?')), version, false));
}

void Session::linger() {
  // Half-close, then read and drop what the client still sends (the rest of a refused
  // body) for a short while, so that it reads our response instead of a reset.
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  if (ec) return close();
  state_ = State::writing;
  stream_.expires_after(
      std::min<std::chrono::milliseconds>(ctx_.transport.request_timeout, std::chrono::seconds(2)));
  drain();
}

void Session::drain() {
  stream_.async_read_some(net::buffer(drain_),
                          [self = shared_from_this()](beast::error_code ec, std::size_t) {
                            if (ec) return self->close();
                            self->drain();
                          });
}

void Session::finish_request() {
  if (!counted_) return;
  counted_ = false;
  ctx_.metrics.request_finished();
}

void Session::close() {
  if (state_ == State::closed) return;
  finish_request();
  state_ = State::closed;
  timer_.cancel();
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
  stream_.close();
}

}  // namespace adit::server
