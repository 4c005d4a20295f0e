#pragma once
// adit-server's configuration: one plain struct with defaults and units, filled from
// the command line and/or a config file (INI or TOML, CLI11's --config), validated here.

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "adit/localize/localizer_config.hpp"

namespace adit::server {

struct MapSpec {
  std::string name;            ///< the {map} of /v1/maps/{map}
  std::filesystem::path file;  ///< the map package
};

struct ServerOptions {
  std::vector<MapSpec> maps;
  std::string host = "127.0.0.1";                 ///< loopback unless asked otherwise
  unsigned short port = 8080;                     ///< 0 picks a free port (printed on stdout)
  std::size_t body_limit = std::size_t{1} << 30;  ///< bytes of a request body (1 GiB)
  int io_threads = 2;                             ///< threads running the sockets
  int workers = 1;                                ///< compute threads running localization
  std::size_t queue = 8;                          ///< localize jobs waiting for a worker before 503
  std::chrono::milliseconds request_timeout{std::chrono::seconds(120)};  ///< to receive a request
  std::chrono::milliseconds idle_timeout{std::chrono::seconds(30)};      ///< keep-alive wait
  std::chrono::milliseconds drain_timeout{std::chrono::seconds(10)};     ///< after SIGTERM
  std::size_t max_connections = 0;  ///< open at once (0: from the descriptor limit)
  int retry_after_s = 2;            ///< Retry-After of a 503, seconds
  std::string token;  ///< bearer token required on every route but /healthz; empty: none
  std::filesystem::path three_root = "/usr/share/javascript/three";  ///< three.js for the viewer
  /// Every map's Localizer: defaults, then the --config file's [localizer] section, then
  /// --localizer-config FILE (docs/configuration.md).
  localize::LocalizerConfig localizer;
};

/// The outcome of parsing a command line: options, or an exit code and text (--help,
/// usage errors) for main() to print.
struct ParsedOptions {
  std::optional<ServerOptions> options;
  int exit_code = 0;
  std::string message;  ///< printed to stdout when exit_code is 0 (help), else stderr
};

/// Parses argv (and --config FILE, --localizer-config FILE); ADIT_TOKEN in the environment supplies
/// the token when neither the command line nor the config sets one.
ParsedOptions parse_options(int argc, const char* const* argv);

/// "NAME=FILE" -> MapSpec; throws std::invalid_argument naming the problem.
MapSpec parse_map_spec(const std::string& text);

/// "HOST:PORT", "[v6]:PORT" or ":PORT" -> host and port; throws std::invalid_argument.
void parse_listen(const std::string& text, std::string& host, unsigned short& port);

}  // namespace adit::server
