#include "options.hpp"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdlib>
#include <set>
#include <stdexcept>

#include "adit/localize/settings.hpp"
#include "localizer_settings.hpp"

namespace adit::server {
namespace {

bool valid_map_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (!ok) return false;
  }
  return true;
}

std::chrono::milliseconds seconds_to_ms(double s, const char* what) {
  if (!(s >= 0.1 && s <= 86400.0)) {
    throw std::invalid_argument(std::string(what) + " must be between 0.1 and 86400 seconds");
  }
  return std::chrono::milliseconds(static_cast<long long>(s * 1000.0 + 0.5));
}

}  // namespace

MapSpec parse_map_spec(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw std::invalid_argument("--map '" + text + "': expected NAME=FILE");
  }
  MapSpec spec{text.substr(0, eq), text.substr(eq + 1)};
  if (!valid_map_name(spec.name)) {
    throw std::invalid_argument(
        "--map '" + text + "': NAME must be 1-64 characters of letters, digits, '-', '_', '.'");
  }
  if (spec.file.empty()) throw std::invalid_argument("--map '" + text + "': FILE is empty");
  return spec;
}

void parse_listen(const std::string& text, std::string& host, unsigned short& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument("--listen '" + text + "': expected HOST:PORT");
  }
  std::string h = text.substr(0, colon);
  const std::string p = text.substr(colon + 1);
  if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  if (h.empty()) h = "127.0.0.1";
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(p.data(), p.data() + p.size(), value);
  if (p.empty() || ec != std::errc() || ptr != p.data() + p.size() || value > 65535) {
    throw std::invalid_argument("--listen '" + text + "': PORT must be 0-65535");
  }
  host = h;
  port = static_cast<unsigned short>(value);
}

namespace {

// What the command line and the config file give as text or other units, before checks.
struct RawOptions {
  std::vector<std::string> maps;
  std::string listen = "127.0.0.1:8080";
  double body_limit_mib = 0;  // ServerOptions::body_limit's, in MiB
  double request_timeout_s = 120, idle_timeout_s = 30, drain_timeout_s = 10;
  std::string localizer_config;
  bool help_localizer = false;
};

void add_config_options(CLI::App& app, RawOptions& r) {
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_config(
      "--config", "",
      "Read any of these options from a TOML/INI file (key = value, the long option name "
      "without dashes; repeat 'map' as an array: map = [\"a=a.adm\", \"b=b.adm\"]) and the "
      "Localizer's settings from its [localizer] section; an unknown key is an error");
  app.add_option("--localizer-config", r.localizer_config,
                 "A TOML/INI file of Localizer settings (at its top or under [localizer]), "
                 "applied after --config's; docs/configuration.md and --help-localizer list them");
  app.add_flag("--help-localizer", r.help_localizer,
               "Print every Localizer setting with its default, unit and meaning, and exit");
}

void add_transport_options(CLI::App& app, ServerOptions& o, RawOptions& r) {
  app.add_option("--map", r.maps,
                 "A map package to serve, NAME=FILE (repeatable); NAME is the {map} in URLs");
  app.add_option("--listen", r.listen,
                 "Address to listen on, HOST:PORT; loopback by default; port 0 picks a free port "
                 "and prints 'listening on http://HOST:PORT' on stdout")
      ->capture_default_str();
  app.add_option("--body-limit-mib", r.body_limit_mib,
                 "Largest request body accepted, MiB (larger uploads get 413)")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1e7));
  app.add_option("--io-threads", o.io_threads, "Threads serving sockets (never localization)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--workers", o.workers, "Compute threads running localization jobs")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--queue", o.queue,
                 "Localize jobs that may wait for a worker; beyond it, 503 with Retry-After")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  app.add_option("--request-timeout", r.request_timeout_s,
                 "Seconds a client has to send a whole request (header and body) and read the "
                 "response; a stalled upload is answered 408 after it")
      ->capture_default_str();
  app.add_option("--idle-timeout", r.idle_timeout_s,
                 "Seconds a keep-alive connection may wait for its next request")
      ->capture_default_str();
  app.add_option("--drain-timeout", r.drain_timeout_s,
                 "Seconds after SIGTERM that uploads and answers in transfer may take; a body "
                 "not received by then is answered 503 (computing jobs finish within their "
                 "timeout_ms)")
      ->capture_default_str();
  app.add_option("--max-connections", o.max_connections,
                 "Connections open at once; more are answered 503 and closed (0: the "
                 "descriptor limit, ulimit -n, less an eighth of it kept for the rest)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
}

void add_service_options(CLI::App& app, ServerOptions& o) {
  app.add_option("--retry-after", o.retry_after_s, "Retry-After seconds sent with a 503")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600));
  app.add_option("--token", o.token,
                 "Bearer token required on every route but /healthz (default: $ADIT_TOKEN; "
                 "empty: no authentication)");
  app.add_option("--three-root", o.three_root,
                 "Directory of three.js (build/three.module.js, examples/jsm/) that the web "
                 "viewer at / loads; Debian's libjs-three installs it at the default")
      ->capture_default_str();
}

// The checks and conversions after parsing; throws std::invalid_argument naming the option.
void finish(ServerOptions& o, const RawOptions& r, const LocalizerSectionReader& reader) {
  for (const auto& m : r.maps) o.maps.push_back(parse_map_spec(m));
  std::set<std::string> names;
  for (const auto& m : o.maps) {
    if (!names.insert(m.name).second) {
      throw std::invalid_argument("--map: the name '" + m.name + "' is given twice");
    }
  }
  parse_listen(r.listen, o.host, o.port);
  o.body_limit = static_cast<std::size_t>(r.body_limit_mib * 1024.0 * 1024.0);
  if (o.body_limit == 0) throw std::invalid_argument("--body-limit-mib is below one byte");
  o.request_timeout = seconds_to_ms(r.request_timeout_s, "--request-timeout");
  o.idle_timeout = seconds_to_ms(r.idle_timeout_s, "--idle-timeout");
  o.drain_timeout = seconds_to_ms(r.drain_timeout_s, "--drain-timeout");
  if (o.token.empty()) {
    if (const char* env = std::getenv("ADIT_TOKEN")) o.token = env;
  }
  apply_localizer_items(reader.localizer_items(), "--config [localizer]", o.localizer);
  if (!r.localizer_config.empty()) read_localizer_file(r.localizer_config, o.localizer);
}

ParsedOptions usage_error(const std::string& message) {
  ParsedOptions out;
  out.exit_code = 2;
  out.message = "adit-server: " + message;
  return out;
}

}  // namespace

ParsedOptions parse_options(int argc, const char* const* argv) {
  CLI::App app{
      "adit-server: localizes LiDAR scans against georeferenced mine map packages over "
      "HTTP/JSON.\nEndpoints: POST /v1/maps/{map}/localize, GET /v1/maps, GET /v1/maps/{map}, "
      "GET /healthz, GET /readyz, GET /metrics, GET /openapi.json; the web viewer at /.",
      "adit-server"};
  ServerOptions o;
  RawOptions r;
  r.body_limit_mib = static_cast<double>(o.body_limit) / (1024.0 * 1024.0);
  auto reader = std::make_shared<LocalizerSectionReader>();
  app.config_formatter(reader);
  add_config_options(app, r);
  add_transport_options(app, o, r);
  add_service_options(app, o);
  ParsedOptions out;
  try {
    app.parse(argc, argv);
    if (r.help_localizer) {
      out.message = localize::settings_markdown();
      return out;
    }
    finish(o, r, *reader);
  } catch (const CLI::CallForHelp&) {
    out.message = app.help();
    return out;
  } catch (const CLI::ConfigError& e) {
    const std::string what = e.what(), prefix = "INI was not able to parse ";
    if (what.rfind(prefix, 0) != 0) return usage_error("--config: " + what);
    return usage_error("--config: unknown key '" + what.substr(prefix.size()) +
                       "' (keys are the long options without dashes; Localizer settings go "
                       "under [localizer])");
  } catch (const CLI::ParseError& e) {
    return usage_error(std::string(e.what()) + "\nRun with --help for usage.");
  } catch (const std::invalid_argument& e) {  // SettingError too
    return usage_error(e.what());
  }
  out.options = std::move(o);
  return out;
}

}  // namespace adit::server
