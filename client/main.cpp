// adit: localize a scan (or raw frames, through the SLAM front end) against a map on an
// adit-server, or list its maps, or build a scan from raw frames.
// Exit codes: 0 localized, 3 not localized, 2 usage or input error (including the
// server's 4xx), 1 server or network error.

#include <unistd.h>
#include <csignal>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "adit/io/atomic_write.hpp"
#include "adit/io/write.hpp"
#include "cmd_scan.hpp"
#include "http.hpp"
#include "report.hpp"
#include "upload.hpp"

namespace {

using namespace adit::client;

constexpr int kLocalized = 0, kServerError = 1, kUsage = 2, kNotLocalized = 3;

int exit_for_status(int status) {
  return status >= 400 && status < 500 ? kUsage : kServerError;
}

std::map<std::string, std::string> auth_headers(const std::string& token) {
  if (token.empty()) return {};
  return {{"Authorization", "Bearer " + token}};
}

int run_localize(const std::string& server, const LocalizeArgs& args, const std::string& token,
                 bool json_out, const std::string& out_file, double timeout_s) {
  const Url url = parse_url(server);
  const Upload up = build_upload(args);
  ProgressDisplay progress("upload " + args.scan.filename().string(), ::isatty(2) != 0);
  auto headers = auth_headers(token);
  headers["Content-Type"] = up.content_type;
  headers["Accept"] = "application/json";
  const Reply reply = request(
      url, "POST", up.path, up.body, headers,
      [&](std::size_t sent, std::size_t total) { progress.update(sent, total); }, timeout_s);
  progress.done();
  if (reply.status != 200) {
    std::cerr << "adit: " << describe_problem(reply.status, reply.body) << "\n";
    return exit_for_status(reply.status);
  }
  nlohmann::json result;
  try {
    result = nlohmann::json::parse(reply.body);
  } catch (const std::exception& e) {
    throw NetworkError(std::string("the server's answer is not JSON: ") + e.what());
  }
  if (!out_file.empty()) {
    try {
      adit::io::write_atomically(out_file,
                                 [&](std::ostream& out) { out << result.dump(2) << "\n"; });
    } catch (const adit::io::WriteError& e) {
      throw UsageError(std::string("-o ") + e.what());
    }
  }
  if (json_out) {
    std::cout << result.dump(2) << "\n";
  } else {
    print_result(std::cout, result);
  }
  return result.value("localized", false) ? kLocalized : kNotLocalized;
}

// A temporary folder for the front end's output, removed with it.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string templ = (std::filesystem::temp_directory_path() / "adit-localize-XXXXXX").string();
    if (!::mkdtemp(templ.data())) throw UsageError("cannot create a temporary folder in " + templ);
    path = templ;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

int run_maps(const std::string& server, const std::string& token, bool json_out, double timeout_s) {
  const Url url = parse_url(server);
  const Reply reply = request(url, "GET", "/v1/maps", "", auth_headers(token), {}, timeout_s);
  if (reply.status != 200) {
    std::cerr << "adit: " << describe_problem(reply.status, reply.body) << "\n";
    return exit_for_status(reply.status);
  }
  const auto maps = nlohmann::json::parse(reply.body);
  if (json_out) {
    std::cout << maps.dump(2) << "\n";
  } else {
    print_maps(std::cout, maps);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // A write past `ulimit -f` then fails with EFBIG, an error naming the file, not a kill.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"adit: find where a LiDAR scan is in a mine's survey grid, using an adit-server."};
  app.require_subcommand(1);
  std::string server = "http://127.0.0.1:8080";
  std::string token;
  if (const char* env = std::getenv("ADIT_TOKEN")) token = env;
  bool json_out = false;
  double timeout_s = 600;

  auto* loc = app.add_subcommand("localize", "Upload a scan and print where it is");
  LocalizeArgs args;
  std::string scan, trajectory, out_file;
  loc->add_option("--server", server, "Server URL, http://HOST:PORT")->capture_default_str();
  loc->add_option("--map", args.map, "Map name on the server (see `adit maps`)")->required();
  auto* scan_opt = loc->add_option("scan", scan, "Scan file: LAS, PLY, PCD or XYZ");
  auto* traj_opt =
      loc->add_option("--trajectory", trajectory,
                      "TUM trajectory of the scan (t x y z qx qy qz qw), returned in the grid");
  ScanArgs frames;
  auto* frames_opt =
      loc->add_option("--frames", frames.frames,
                      "Instead of a scan: a folder of raw LiDAR frames (as `adit scan` takes); "
                      "the SLAM front end builds the scan and its trajectory, then uploads them")
          ->check(CLI::ExistingDirectory)
          ->excludes(scan_opt)
          ->excludes(traj_opt);
  loc->add_option("--imu", frames.imu, "With --frames: IMU CSV t,gx,gy,gz,ax,ay,az")
      ->check(CLI::ExistingFile)
      ->needs(frames_opt);
  loc->add_flag("--gravity-aligned", args.gravity_aligned,
                "The scan's z axis is up (levelled by an IMU to about 0.2 deg): search x, y, "
                "z and yaw only; ICP holds the tilt to that");
  loc->add_option("--prior", args.prior, "E,N,H,R: search within R metres of grid point E,N,H");
  loc->add_option("--format", args.format, "Scan format (las, pcd, ply, xyz); default: detect");
  loc->add_option("--max-hypotheses", args.max_hypotheses, "Distinct candidates returned")
      ->check(CLI::Range(1, 100));
  loc->add_option("--timeout-ms", args.timeout_ms, "Server-side localization budget, ms")
      ->check(CLI::Range(1, 600000));
  loc->add_flag("--json", json_out, "Print the server's JSON instead of the readable block");
  loc->add_option("-o,--output", out_file, "Also write the JSON result to this file");
  loc->add_option("--token", token, "Bearer token (default: $ADIT_TOKEN)");
  loc->add_option("--timeout", timeout_s, "Seconds to wait for the whole exchange")
      ->capture_default_str();

  auto* maps = app.add_subcommand("maps", "List the server's maps");
  maps->add_option("--server", server, "Server URL, http://HOST:PORT")->capture_default_str();
  maps->add_flag("--json", json_out, "Print the server's JSON");
  maps->add_option("--token", token, "Bearer token (default: $ADIT_TOKEN)");
  maps->add_option("--timeout", timeout_s, "Seconds to wait")->capture_default_str();

  adit::client::add_scan_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kUsage;
  }
  try {
    if (loc->parsed()) {
      if (frames.frames.empty() && scan.empty())
        throw UsageError("localize needs a scan file or --frames DIR (see adit localize --help)");
      std::optional<TempDir> built;
      if (!frames.frames.empty()) {  // the front end first, then upload what it built
        built.emplace();
        frames.out = built->path.string();
        const auto r = [&] {
          try {
            return scan_frames(frames);
          } catch (const std::exception& e) {
            throw UsageError(std::string("--frames ") + frames.frames + ": " + e.what());
          }
        }();
        std::cerr << "scan: " << r.frames.size() << " frames, " << r.distance_m << " m"
                  << (r.imu ? ", with IMU" : "") << ", " << r.stretches.size()
                  << " degenerate stretch(es)\n";
        scan = (built->path / ("cloud." + frames.format)).string();
        trajectory = (built->path / "trajectory.tum").string();
      }
      args.scan = scan;
      if (!trajectory.empty()) args.trajectory = trajectory;
      return run_localize(server, args, token, json_out, out_file, timeout_s);
    }
    return run_maps(server, token, json_out, timeout_s);
  } catch (const UsageError& e) {
    std::cerr << "adit: " << e.what() << "\n";
    return kUsage;
  } catch (const NetworkError& e) {
    std::cerr << "adit: " << e.what() << "\n";
    return kServerError;
  } catch (const std::exception& e) {
    std::cerr << "adit: " << e.what() << "\n";
    return kServerError;
  }
}
