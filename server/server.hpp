#pragma once
// The whole server: an io_context on a few threads, a listener, the sessions, the
// compute pool and the handler. run() blocks until stop() (or SIGTERM/SIGINT when
// asked to watch them): it stops accepting, lets in-flight requests finish, returns.

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "compute_pool.hpp"
#include "handler.hpp"
#include "listener.hpp"
#include "map_registry.hpp"
#include "metrics.hpp"
#include "session.hpp"

namespace adit::server {

struct ServerConfig {
  int io_threads = 2;
  int workers = 1;
  std::size_t queue = 8;
  /// Connections open at once; more are answered 503 and closed (0: the process's descriptor
  /// limit less a reserve for maps, logs and the listener).
  std::size_t max_connections = 0;
  TransportConfig transport;
  HandlerConfig handler;
};

class Server {
 public:
  /// `maps` must outlive the server.
  Server(const MapRegistry& maps, const ServerConfig& config);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Binds HOST:PORT (port 0: any free port); returns the bound endpoint.
  tcp::endpoint listen(const std::string& host, unsigned short port);
  /// Serves until stop(); with `watch_signals`, SIGTERM and SIGINT call stop().
  void run(bool watch_signals);
  /// Graceful stop; thread-safe, idempotent.
  void stop();

  Metrics& metrics() { return metrics_; }
  /// The connection cap in force (ServerConfig::max_connections, or from the descriptor limit).
  std::size_t max_connections() const { return max_connections_; }

 private:
  bool track(const std::shared_ptr<Session>& session);

  ServerConfig config_;
  Metrics metrics_;
  Handler handler_;
  net::io_context ioc_;
  ComputePool pool_;
  SessionContext context_;
  std::shared_ptr<Listener> listener_;
  std::unique_ptr<net::signal_set> signals_;
  std::mutex mutex_;
  std::vector<std::weak_ptr<Session>> sessions_;
  std::size_t max_connections_ = 0;
  bool stopping_ = false;
};

}  // namespace adit::server
