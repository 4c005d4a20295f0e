// The real adit-server binary through real sockets: command line, config file,
// endpoints, limits, timeouts, malformed clients, the token, and SIGTERM.

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "http_client.hpp"
#include "openapi.hpp"
#include "run_command.hpp"
#include "schema_check.hpp"
#include "server_process.hpp"

using namespace adit::test;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

std::string raw_header(const std::string& target, std::size_t content_length) {
  return "POST " + target +
         " HTTP/1.1\r\nHost: t\r\nContent-Type: application/octet-stream\r\nContent-Length: " +
         std::to_string(content_length) + "\r\n\r\n";
}

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("adit-test-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(ServerBinary, HelpExplainsEveryOption) {
  const auto r = run_command({server_binary(), "--help"}, 30);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* flag :
       {"--map", "--listen", "--config", "--body-limit-mib", "--io-threads", "--workers", "--queue",
        "--request-timeout", "--idle-timeout", "--retry-after", "--token", "NAME=FILE", "port 0"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
}

TEST(ServerBinary, BadCommandLinesExit2WithAReason) {
  const auto listen = run_command({server_binary(), "--listen", "localhost"}, 30);
  EXPECT_EQ(listen.exit_code, 2);
  EXPECT_NE(listen.err.find("HOST:PORT"), std::string::npos) << listen.err;
  const auto map = run_command({server_binary(), "--map", "nofile"}, 30);
  EXPECT_EQ(map.exit_code, 2);
  EXPECT_NE(map.err.find("NAME=FILE"), std::string::npos) << map.err;
  const auto twice = run_command({server_binary(), "--map", "a=x.adm", "--map", "a=y.adm"}, 30);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("twice"), std::string::npos) << twice.err;
  const auto missing = run_command(
      {server_binary(), "--map", "demo=/nonexistent/demo.adm", "--listen", "127.0.0.1:0"}, 30);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/demo.adm"), std::string::npos) << missing.err;
  const auto timeout = run_command({server_binary(), "--request-timeout", "0"}, 30);
  EXPECT_EQ(timeout.exit_code, 2);
  EXPECT_EQ(run_command({server_binary(), "--no-such-flag"}, 30).exit_code, 2);
  EXPECT_EQ(run_command({server_binary(), "--config", "/nonexistent.ini"}, 30).exit_code, 2);
}

TEST(ServerBinary, ServesEndpointsAndStopsOnSigterm) {
  ServerProcess server({});
  EXPECT_NE(server.port(), 0);
  const json& doc = adit::server::openapi_document();
  const auto check = [&](const std::string& target, const std::string& route,
                         int status) -> HttpReply {
    const auto r = http_request(server.port(), "GET", target);
    EXPECT_EQ(r.status, status) << target << ": " << r.body;
    const std::string type = r.header("content-type");
    const json schema = response_schema(doc, route, "get", r.status, type);
    EXPECT_FALSE(schema.is_null()) << route << " " << r.status << " " << type;
    if (!schema.is_null() && type.find("json") != std::string::npos) {
      const auto errors = validate(r.json(), schema, doc);
      EXPECT_TRUE(errors.empty()) << target << ": " << errors.front();
    }
    return r;
  };
  EXPECT_EQ(check("/healthz", "/healthz", 200).json()["status"], "ok");
  check("/readyz", "/readyz", 503);  // no map loaded
  EXPECT_EQ(check("/v1/maps", "/v1/maps", 200).json()["maps"], json::array());
  const auto served_doc = check("/openapi.json", "/openapi.json", 200).json();
  EXPECT_EQ(served_doc, doc);
  const auto unknown = check("/v1/maps/demo", "/v1/maps/{map}", 404);
  EXPECT_NE(unknown.json()["detail"].get<std::string>().find("demo"), std::string::npos);
  // A response is counted once its last byte is sent, which may be just after the client
  // has read it: poll briefly for the 404.
  auto metrics = check("/metrics", "/metrics", 200);
  for (int i = 0; i < 50 && metrics.body.find("adit_http_requests_total{status=\"404\"} 1") ==
                                std::string::npos;
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    metrics = check("/metrics", "/metrics", 200);
  }
  EXPECT_NE(metrics.body.find("adit_http_requests_total{status=\"404\"} 1"), std::string::npos)
      << metrics.body;
  EXPECT_NE(metrics.body.find("adit_maps_loaded 0"), std::string::npos);
  EXPECT_EQ(http_request(server.port(), "POST", "/v1/maps/demo/localize", "1 2 3\n",
                         "application/octet-stream")
                .status,
            404);
  EXPECT_EQ(http_request(server.port(), "PUT", "/healthz").status, 405);
  EXPECT_EQ(server.terminate(), 0) << server.output();
  EXPECT_NE(server.output().find("stopped"), std::string::npos);
}

TEST(ServerBinary, OversizedTruncatedStalledAndMalformedClients) {
  ServerProcess server(
      {"--body-limit-mib", "0.01", "--request-timeout", "1", "--idle-timeout", "2"});
  const auto port = server.port();
  {  // oversized: 1 MiB declared, limit 10 KiB
    RawConnection c(port);
    c.send(raw_header("/v1/maps/demo/localize", 1 << 20) + std::string(4096, '7'));
    const auto raw = c.read_all(5000ms);
    EXPECT_EQ(status_of(raw), 413) << raw;
    EXPECT_NE(raw.find("10485 bytes"), std::string::npos) << raw;
  }
  EXPECT_EQ(http_request(port, "GET", "/healthz").status, 200);
  {  // truncated: Content-Length larger than what is sent, then close
    RawConnection c(port);
    c.send(raw_header("/v1/maps/demo/localize", 5000) + "1 2 3\n4 5 6\n");
    c.close();
  }
  EXPECT_EQ(http_request(port, "GET", "/healthz").status, 200);
  {  // stalled mid-body: others are answered meanwhile; the stalled one is dropped
    RawConnection stalled(port);
    stalled.send(raw_header("/v1/maps/demo/localize", 5000) + "1 2 3\n");
    EXPECT_EQ(http_request(port, "GET", "/v1/maps").status, 200);
    EXPECT_TRUE(stalled.closed_by_peer(6000ms));
  }
  {  // not HTTP at all
    RawConnection c(port);
    c.send("GARBAGE\r\n\r\n");
    EXPECT_EQ(status_of(c.read_all(5000ms)), 400);
  }
  EXPECT_EQ(http_request(port, "GET", "/healthz").status, 200);
  EXPECT_TRUE(server.running());
  EXPECT_EQ(server.terminate(), 0) << server.output();
}

TEST(ServerBinary, TokenFromEnvironmentGuardsEverythingButHealthz) {
  ServerProcess server({}, 60, {"ADIT_TOKEN=tok-123"});
  EXPECT_EQ(http_request(server.port(), "GET", "/healthz").status, 200);
  const auto denied = http_request(server.port(), "GET", "/v1/maps");
  EXPECT_EQ(denied.status, 401);
  EXPECT_EQ(denied.header("content-type"), "application/problem+json");
  EXPECT_EQ(http_request(server.port(), "GET", "/openapi.json").status, 401);
  EXPECT_EQ(
      http_request(server.port(), "GET", "/v1/maps", "", "", {{"Authorization", "Bearer tok-123"}})
          .status,
      200);
  EXPECT_EQ(server.terminate(), 0);
}

TEST(ServerBinary, ConfigFileSetsOptions) {
  const auto ini = temp_file("server.ini",
                             "# adit-server configuration\nbody-limit-mib = 0.001\n"
                             "token = from-config\nworkers = 2\nqueue = 3\n");
  ServerProcess server({"--config", ini.string()});
  EXPECT_EQ(http_request(server.port(), "GET", "/v1/maps").status, 401);
  const auto ok = http_request(server.port(), "GET", "/metrics", "", "",
                               {{"Authorization", "Bearer from-config"}});
  EXPECT_EQ(ok.status, 200);
  EXPECT_NE(ok.body.find("adit_compute_queue_capacity 3"), std::string::npos) << ok.body;
  RawConnection c(server.port());
  c.send(raw_header("/v1/maps/demo/localize", 5000) + std::string(100, '1'));
  EXPECT_EQ(status_of(c.read_all(5000ms)), 413);
  EXPECT_EQ(server.terminate(), 0);
  std::filesystem::remove(ini);
}

TEST(ServerBinary, SigtermFinishesARequestInProgressThenExits0) {
  ServerProcess server({"--request-timeout", "20"});
  RawConnection idle(server.port());
  RawConnection uploading(server.port());
  const std::string body = "1 2 3\n4 5 6\n";
  // A route that reads the whole body before it answers (405: /v1/maps is GET only).
  uploading.send(raw_header("/v1/maps", body.size()) + body.substr(0, 6));
  EXPECT_EQ(http_request(server.port(), "GET", "/healthz").status, 200);  // both accepted
  server.signal_terminate();
  EXPECT_TRUE(idle.closed_by_peer(5000ms));  // waiting for a request: closed at once
  EXPECT_TRUE(server.running());             // the upload in progress holds the exit
  uploading.send(body.substr(6));
  const std::string raw = uploading.read_all(5000ms);
  EXPECT_EQ(status_of(raw), 405) << raw;  // answered in full
  EXPECT_NE(raw.find("Connection: close"), std::string::npos) << raw;
  EXPECT_EQ(server.terminate(20), 0) << server.output();
}

TEST(ServerBinary, ConfigFileRefusesUnknownKeysAndBadLocalizerSettings) {
  const auto check = [](const std::string& name, const std::string& text,
                        const std::vector<std::string>& expected) {
    const auto cfg = temp_file(name, text);
    const auto r = run_command({server_binary(), "--config", cfg.string()}, 30);
    EXPECT_EQ(r.exit_code, 2) << text;
    for (const auto& e : expected)
      EXPECT_NE(r.err.find(e), std::string::npos) << e << ": " << r.err;
    std::filesystem::remove(cfg);
  };
  check("typo.toml", "wokers = 2\n", {"unknown key 'wokers'"});
  check("unknown.toml", "[localizer]\nicp_fine_distanse = 0.2\n",
        {"--config [localizer]", "unknown localizer setting 'icp_fine_distanse'"});
  check("range.toml", "[localizer]\nverdict.min_score = 3\n",
        {"'verdict.min_score'", "'3'", "[0, 1]"});
  check("section.toml", "[localizer.ransac]\nnum_hypotheses = many\n",
        {"'ransac.num_hypotheses'", "'many'", "whole number"});
  check("kernel.toml", "[localizer]\nicp_fine_kernel = \"gauss\"\n",
        {"'icp_fine_kernel'", "tukey"});
  const auto missing =
      run_command({server_binary(), "--localizer-config", "/nonexistent.toml"}, 30);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent.toml"), std::string::npos) << missing.err;
}

TEST(ServerBinary, DocumentedConfigurationParses) {
  // docs/configuration.md's example file: accepted up to loading its (absent) map.
  std::ifstream in(ADIT_SOURCE_DIR "/docs/configuration.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  const auto begin = text.find("```toml\n"), end = text.find("```", begin + 8);
  ASSERT_NE(begin, std::string::npos);
  const auto cfg = temp_file("documented.toml", text.substr(begin + 8, end - begin - 8));
  const auto r = run_command({server_binary(), "--config", cfg.string()}, 30);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/var/lib/adit/maps/jinchuan.adm"), std::string::npos) << r.err;
  std::filesystem::remove(cfg);
}

TEST(ServerBinary, HelpLocalizerListsTheSettings) {
  const auto r = run_command({server_binary(), "--help-localizer"}, 30);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"| `verdict.min_score` | `0.35` |", "| `turn_probe_m` | `0.5,1` |",
                           "| `icp_fine_kernel` | `cauchy` |"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
}

TEST(ServerBinary, SigtermDrainDeadlineEndsAStalledUploadWith503) {
  // Without the drain deadline the stalled upload would hold the exit for the whole request
  // timeout (60 s here).
  ServerProcess server({"--request-timeout", "60", "--drain-timeout", "1"});
  RawConnection stalled(server.port());
  stalled.send(raw_header("/v1/maps", 1000) + "1 2 3\n");
  EXPECT_EQ(http_request(server.port(), "GET", "/healthz").status, 200);  // accepted
  server.signal_terminate();
  const std::string raw = stalled.read_all(15000ms);
  EXPECT_EQ(status_of(raw), 503) << raw;
  EXPECT_NE(raw.find("shutting down"), std::string::npos) << raw;
  EXPECT_EQ(server.terminate(15), 0) << server.output();
}

TEST(ServerBinary, OutOfDescriptorsItWaitsAndAnswers503) {
  // 64 descriptors, 80 idle connections: the cap (64 less a reserve of 16) answers the rest
  // 503, the accept loop does not spin on EMFILE, and the server still answers.
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &saved), 0);
  rlimit low = saved;
  low.rlim_cur = 64;
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &low), 0);
  std::unique_ptr<ServerProcess> server;
  try {
    server = std::make_unique<ServerProcess>(std::vector<std::string>{});  // inherits 64
  } catch (...) {
    ::setrlimit(RLIMIT_NOFILE, &saved);
    throw;
  }
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &saved), 0);
  const auto cpu_s = [&] {  // utime + stime of the server, seconds
    std::ifstream in("/proc/" + std::to_string(server->pid()) + "/stat");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream fields(text.substr(text.rfind(')') + 2));
    std::string f;
    double ticks = 0;
    for (int i = 3; i <= 15 && fields >> f; ++i)
      if (i == 14 || i == 15) ticks += std::stod(f);
    return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
  };
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 80; ++i) idle.push_back(std::make_unique<RawConnection>(server->port()));
  std::this_thread::sleep_for(500ms);
  const double before = cpu_s();
  std::this_thread::sleep_for(2000ms);
  EXPECT_LT(cpu_s() - before, 0.5) << "the accept loop spins";
  bool refused = false;  // one of the last connections, past the cap, was told why
  for (std::size_t i = idle.size(); i-- > 48 && !refused;) {
    const std::string raw = idle[i]->read_all(3000ms);
    refused = status_of(raw) == 503 && raw.find("too many connections") != std::string::npos;
  }
  EXPECT_TRUE(refused);
  idle.clear();  // the descriptors come back: the server answers again
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(http_request(server->port(), "GET", "/healthz").status, 200);
  EXPECT_EQ(server->terminate(), 0) << server->output();
}

TEST(ServerBinary, ConfigFileNamesMaps) {
  // Maps come from the config file too (TOML array); a missing package is named.
  const auto cfg = temp_file("maps.toml", "map = [\"demo=/nonexistent/demo-from-config.adm\"]\n");
  const auto r =
      run_command({server_binary(), "--config", cfg.string(), "--listen", "127.0.0.1:0"}, 30);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/demo-from-config.adm"), std::string::npos) << r.err;
  std::filesystem::remove(cfg);
}
