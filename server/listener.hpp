#pragma once
// Accepts connections and starts a Session on its own strand for each.

#include <functional>
#include <memory>

#include "session.hpp"

namespace adit::server {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  using OnSession = std::function<void(const std::shared_ptr<Session>&)>;

  /// Binds and listens; throws boost::system::system_error (address in use, ...).
  Listener(const SessionContext& context, const tcp::endpoint& endpoint, OnSession on_session);
  void start();
  /// Stops accepting (thread-safe).
  void stop();
  tcp::endpoint local_endpoint() const { return acceptor_.local_endpoint(); }

 private:
  void do_accept();

  const SessionContext& ctx_;
  tcp::acceptor acceptor_;
  OnSession on_session_;
};

}  // namespace adit::server
