// adit-server: localizes LiDAR scans against map packages over HTTP/JSON.

#include <exception>
#include <iostream>

#include "map_loader.hpp"
#include "options.hpp"
#include "server.hpp"

int main(int argc, char** argv) {
  using namespace adit::server;
  const ParsedOptions parsed = parse_options(argc, argv);
  if (!parsed.options) {
    (parsed.exit_code == 0 ? std::cout : std::cerr) << parsed.message << '\n';
    return parsed.exit_code;
  }
  const ServerOptions& o = *parsed.options;
  MapRegistry maps;
  try {
    for (const auto& spec : o.maps) {
      maps.add(load_map(spec, o.localizer));
      std::cout << "loaded map " << spec.name << " from " << spec.file.string() << " (version "
                << maps.find(spec.name)->version << ")" << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "adit-server: error: " << e.what() << '\n';
    return 2;
  }
  if (maps.size() == 0) {
    std::cerr << "adit-server: warning: no --map given; /readyz answers 503 and every "
                 "localize request 404\n";
  }
  ServerConfig config;
  config.io_threads = o.io_threads;
  config.workers = o.workers;
  config.queue = o.queue;
  config.transport.body_limit = o.body_limit;
  config.transport.request_timeout = o.request_timeout;
  config.transport.idle_timeout = o.idle_timeout;
  config.transport.drain_timeout = o.drain_timeout;
  config.max_connections = o.max_connections;
  config.handler.token = o.token;
  config.handler.retry_after_s = o.retry_after_s;
  config.handler.viewer.three_root = o.three_root;
  try {
    Server server(maps, config);
    const auto endpoint = server.listen(o.host, o.port);
    const auto address = endpoint.address();
    std::cout << "listening on http://"
              << (address.is_v6() ? "[" + address.to_string() + "]" : address.to_string()) << ':'
              << endpoint.port() << std::endl;
    server.run(true);
    std::cout << "adit-server: stopped" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "adit-server: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
