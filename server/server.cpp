#include "server.hpp"

#include <sys/resource.h>
#include <boost/asio/post.hpp>

#include <algorithm>
#include <csignal>
#include <thread>

namespace adit::server {
namespace {

// Each connection holds one descriptor; the rest of the process (maps, logs, the listener,
// epoll, a job's temporary files) keeps a reserve of them.
std::size_t connection_cap(std::size_t configured) {
  if (configured > 0) return configured;
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return 10000;
  const auto fds = static_cast<std::size_t>(limit.rlim_cur);
  const std::size_t reserve = std::max<std::size_t>(16, fds / 8);
  return std::clamp<std::size_t>(fds > reserve ? fds - reserve : 1, 1, 10000);
}

}  // namespace

Server::Server(const MapRegistry& maps, const ServerConfig& config)
    : config_(config),
      handler_(maps, metrics_, config.handler),
      ioc_(config.io_threads),
      pool_(config.workers, config.queue, &metrics_),
      context_{handler_, pool_, metrics_, ioc_, config.transport},
      max_connections_(connection_cap(config.max_connections)) {
  metrics_.set_maps_loaded(maps.size());
}

Server::~Server() {
  stop();
  pool_.shutdown();
}

tcp::endpoint Server::listen(const std::string& host, unsigned short port) {
  const tcp::endpoint endpoint(net::ip::make_address(host), port);
  listener_ = std::make_shared<Listener>(
      context_, endpoint, [this](const std::shared_ptr<Session>& s) { return track(s); });
  listener_->start();
  return listener_->local_endpoint();
}

bool Server::track(const std::shared_ptr<Session>& session) {
  std::lock_guard lock(mutex_);
  if (stopping_) {
    session->stop();
  }
  std::erase_if(sessions_, [](const std::weak_ptr<Session>& w) { return w.expired(); });
  if (sessions_.size() >= max_connections_) return false;
  sessions_.push_back(session);
  return true;
}

void Server::run(bool watch_signals) {
  if (watch_signals) {
    signals_ = std::make_unique<net::signal_set>(ioc_, SIGINT, SIGTERM);
    signals_->async_wait([this](const boost::system::error_code& ec, int) {
      if (!ec) stop();
    });
  }
  std::vector<std::thread> threads;
  for (int i = 1; i < config_.io_threads; ++i) threads.emplace_back([this] { ioc_.run(); });
  ioc_.run();
  for (auto& t : threads) t.join();
  pool_.shutdown();
}

void Server::stop() {
  std::vector<std::shared_ptr<Session>> live;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    for (const auto& w : sessions_) {
      if (auto s = w.lock()) live.push_back(std::move(s));
    }
  }
  if (listener_) listener_->stop();
  for (const auto& s : live) s->stop();
  net::post(ioc_, [this] {
    if (signals_) {
      boost::system::error_code ec;
      signals_->cancel(ec);
    }
  });
}

}  // namespace adit::server
