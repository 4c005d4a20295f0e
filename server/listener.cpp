#include "listener.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>

namespace adit::server {

Listener::Listener(const SessionContext& context, const tcp::endpoint& endpoint,
                   OnSession on_session)
    : ctx_(context),
      acceptor_(net::make_strand(context.ioc)),
      pause_(acceptor_.get_executor()),
      on_session_(std::move(on_session)) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(net::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(net::socket_base::max_listen_connections);
}

void Listener::start() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] { self->do_accept(); });
}

void Listener::stop() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] {
    beast::error_code ec;
    self->acceptor_.close(ec);
    self->pause_.cancel();
  });
}

void Listener::do_accept() {
  acceptor_.async_accept(net::make_strand(ctx_.ioc),
                         [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
                           self->on_accept(ec, std::move(socket));
                         });
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
  if (ec) {
    // Out of descriptors or memory (EMFILE, ENFILE, ENOBUFS), the pending connection stays
    // queued and accept fails again at once: wait for sessions to close instead of spinning.
    return pause_then_accept();
  }
  auto session = std::make_shared<Session>(std::move(socket), ctx_);
  if (on_session_(session)) {
    session->start();
  } else {
    session->refuse("too many connections are open; retry shortly");
  }
  do_accept();
}

void Listener::pause_then_accept() {
  pause_.expires_after(std::chrono::milliseconds(50));
  pause_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (ec || !self->acceptor_.is_open()) return;
    self->do_accept();
  });
}

}  // namespace adit::server
