#include "server.hpp"

#include <boost/asio/post.hpp>
#include <csignal>
#include <thread>

namespace adit::server {

Server::Server(const MapRegistry& maps, const ServerConfig& config)
    : config_(config),
      handler_(maps, metrics_, config.handler),
      ioc_(config.io_threads),
      pool_(config.workers, config.queue, &metrics_),
      context_{handler_, pool_, metrics_, ioc_, config.transport} {
  metrics_.set_maps_loaded(maps.size());
}

Server::~Server() {
  stop();
  pool_.shutdown();
}

tcp::endpoint Server::listen(const std::string& host, unsigned short port) {
  const tcp::endpoint endpoint(net::ip::make_address(host), port);
  listener_ = std::make_shared<Listener>(context_, endpoint,
                                         [this](const std::shared_ptr<Session>& s) { track(s); });
  listener_->start();
  return listener_->local_endpoint();
}

void Server::track(const std::shared_ptr<Session>& session) {
  std::lock_guard lock(mutex_);
  if (stopping_) {
    session->stop();
  }
  std::erase_if(sessions_, [](const std::weak_ptr<Session>& w) { return w.expired(); });
  sessions_.push_back(session);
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
