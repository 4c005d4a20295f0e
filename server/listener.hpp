#pragma once
// Accepts connections and starts a Session on its own strand for each; one that the server
// does not admit (too many open) is answered 503. Out of descriptors, it waits, not spins.

#include <boost/asio/steady_timer.hpp>
#include <functional>
#include <memory>

#include "session.hpp"

namespace adit::server {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  /// Called with each new session; false: not admitted (it is answered 503 and closed).
  using OnSession = std::function<bool(const std::shared_ptr<Session>&)>;

  /// Binds and listens; throws boost::system::system_error (address in use, ...).
  Listener(const SessionContext& context, const tcp::endpoint& endpoint, OnSession on_session);
  void start();
  /// Stops accepting (thread-safe).
  void stop();
  tcp::endpoint local_endpoint() const { return acceptor_.local_endpoint(); }

 private:
  void do_accept();
  void on_accept(beast::error_code ec, tcp::socket socket);
  void pause_then_accept();

  const SessionContext& ctx_;
  tcp::acceptor acceptor_;
  net::steady_timer pause_;
  OnSession on_session_;
};

}  // namespace adit::server
