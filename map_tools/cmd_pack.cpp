// adit-map pack CLOUD --crs CRS -o MAP.adm: build a map package from a georeferenced
// map cloud (+ its mapping trajectory for normal orientation and free space).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "adit/geo/crs.hpp"
#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"
#include "adit/map/build.hpp"
#include "adit/map/package.hpp"
#include "adit/map/zones.hpp"
#include "commands.hpp"

namespace adit::map_tools {
namespace {

struct PackOptions {
  std::string cloud;
  std::string trajectory;
  std::string crs;
  std::string zones;
  std::string georef_report;
  std::string output;
  float voxel = 0.5f;
  int octree_level = -1;
  float normal_radius = 1.0f;
  float fpfh_radius = 2.5f;
  double occupancy_resolution = 0.5;
  bool keep_isolated = false;
  bool fixed_isolated_radius = false;
  std::uint32_t index_seed = 1;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::ReadError(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The package records a creation time only when SOURCE_DATE_EPOCH gives one (the
// reproducible-builds convention): the same input and options give the same bytes.
std::optional<std::string> creation_time() {
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (epoch == nullptr || *epoch == '\0') return std::nullopt;
  char* end = nullptr;
  const long long v = std::strtoll(epoch, &end, 10);
  if (*end != '\0' || v < 0)
    throw CLI::ValidationError(
        "SOURCE_DATE_EPOCH", "must be whole seconds since 1970, not '" + std::string(epoch) + "'");
  const std::time_t t = static_cast<std::time_t>(v);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Stage-by-stage progress on stderr; redrawn in place on a terminal.
class Progress {
 public:
  Progress() : tty_(::isatty(STDERR_FILENO) != 0), t0_(std::chrono::steady_clock::now()) {}
  void operator()(std::string_view stage, double fraction) const {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    char line[128];
    std::snprintf(line, sizeof line, "pack: [%3.0f%%] %-14.*s %7.1f s", fraction * 100.0,
                  static_cast<int>(stage.size()), stage.data(), s);
    std::cerr << (tty_ ? "\r" : "") << line << (tty_ && fraction < 1.0 ? "" : "\n") << std::flush;
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point t0_;
};

nlohmann::json input_json(const std::string& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  return {{"file", std::filesystem::absolute(file).string()}, {"bytes", ec ? 0 : size}};
}

int run_pack(const PackOptions& o) {
  const geo::Crs crs = geo::Crs::parse(o.crs);
  map::BuildConfig c;
  if (o.octree_level >= 0) {
    c.downsample.mode = registration::CellMode::octree;
    c.downsample.octree_level = o.octree_level;
  } else {
    c.downsample.mode = registration::CellMode::voxel;
    c.downsample.voxel_size = o.voxel;
  }
  c.downsample.isolated.enabled = !o.keep_isolated;
  c.normals.radius = o.normal_radius;
  c.fpfh.radius = o.fpfh_radius;
  c.occupancy_resolution = o.occupancy_resolution;
  c.isolated_adapts = !o.fixed_isolated_radius;

  const auto t0 = std::chrono::steady_clock::now();
  std::cerr << "pack: reading " << o.cloud << '\n';
  const io::ReadResult cloud = io::read_cloud(o.cloud);
  if (cloud.cloud.crs.epsg != 0 && crs.epsg() != 0 && cloud.cloud.crs.epsg != crs.epsg())
    throw CLI::ValidationError("--crs",
                               o.cloud + " records EPSG:" + std::to_string(cloud.cloud.crs.epsg) +
                                   " but --crs is " + crs.code());
  Trajectory traj;
  if (!o.trajectory.empty()) traj = io::read_tum(o.trajectory);
  std::vector<map::Zone> zones;
  if (!o.zones.empty()) zones = map::parse_zones(read_text(o.zones), o.zones);
  nlohmann::json provenance{{"tool", "adit-map 0.1.0"}};
  if (const auto created = creation_time()) provenance["created_utc"] = *created;
  provenance["inputs"] = nlohmann::json::array({input_json(o.cloud)});
  provenance["inputs"][0]["points"] = cloud.cloud.size();
  provenance["inputs"][0]["format"] = cloud.encoding;
  if (!o.trajectory.empty()) {
    provenance["inputs"].push_back(input_json(o.trajectory));
    provenance["inputs"].back()["poses"] = traj.size();
  }
  if (!o.zones.empty()) provenance["inputs"].push_back(input_json(o.zones));
  if (!o.georef_report.empty()) {
    try {
      provenance["georef"] = nlohmann::json::parse(read_text(o.georef_report));
    } catch (const nlohmann::json::exception& e) {
      throw io::ReadError(o.georef_report + ": not a georef report: " + e.what());
    }
  }

  const Progress progress;
  map::BuildStats stats;
  map::MapContents contents = map::build_map(cloud.cloud, traj, crs.code(), c, progress, &stats);
  if (contents.feature_index) contents.feature_index->seed = o.index_seed;
  contents.zones = std::move(zones);
  contents.provenance_json = provenance.dump();
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  map::write_package(o.output, contents);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const map::MapPackage check(o.output);  // read back: what we wrote loads
  std::cout << "packed " << o.output << " (map version " << check.version_hex() << ")\n"
            << "  crs         " << crs.code() << " (" << crs.name() << ")\n"
            << "  points      " << stats.input_points << " in, " << stats.isolated_removed
            << " isolated removed, " << stats.downsampled_points << " after " << stats.cell_size
            << " m cells, " << check.size() << " kept (" << stats.invalid_normals_dropped
            << " without a normal, " << stats.invalid_features << " without FPFH)\n"
            << "  spacing     input " << stats.input_spacing_m << " m median, "
            << stats.input_spacing_p90_m << " m p90; isolated radius " << stats.isolated_radius
            << " m\n"
            << "  surface     noise " << stats.surface.noise_m << " m (p90 |r| "
            << stats.surface.noise_p90_m << " m) on " << c.surface_cell << " m cells, "
            << stats.surface.noise_samples << " samples\n"
            << "  normals     oriented toward " << stats.orientation << '\n'
            << "  zones       " << check.zones().size() << '\n'
            << "  size        " << check.file_size() << " bytes\n"
            << "  time        " << total_s << " s (build " << build_s << " s: measure "
            << stats.seconds_measure << ", downsample " << stats.seconds_downsample << ", normals "
            << stats.seconds_normals << ", fpfh " << stats.seconds_fpfh << ", occupancy "
            << stats.seconds_occupancy << ")\n";
  return ok;
}

}  // namespace

void add_pack_command(CLI::App& app) {
  auto o = std::make_shared<PackOptions>();
  auto* cmd = app.add_subcommand(
      "pack",
      "Build a map package (.adm) from a map cloud in grid coordinates: downsampling, oriented "
      "normals, FPFH, an OctoMap of occupied/free space, zones, CRS, provenance.");
  cmd->add_option("cloud", o->cloud, "map cloud in grid coordinates (LAS, PLY, PCD, XYZ)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--trajectory", o->trajectory, "mapping trajectory (TUM, grid coordinates)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--crs", o->crs, "EPSG:5186, EPSG:326NN, utm:52N, tm:...")->required();
  auto* voxel = cmd->add_option("--voxel", o->voxel, "voxel edge, m (default 0.5)")
                    ->check(CLI::Range(0.01f, 100.0f));
  auto* level = cmd->add_option("--octree-level", o->octree_level,
                                "octree level L: cells of bounding cube / 2^L")
                    ->check(CLI::Range(0, 20));
  voxel->excludes(level);
  cmd->add_option("--zones", o->zones, "zones: GeoJSON polygons or CSV name,E,N,zmin,zmax")
      ->check(CLI::ExistingFile);
  cmd->add_option("--georef-report", o->georef_report, "georef report JSON, stored as provenance")
      ->check(CLI::ExistingFile);
  cmd->add_option("--normal-radius", o->normal_radius, "m (default 1.0)")
      ->check(CLI::Range(0.01f, 100.0f));
  cmd->add_option("--fpfh-radius", o->fpfh_radius, "m (default 2.5)")
      ->check(CLI::Range(0.01f, 100.0f));
  cmd->add_option("--occupancy-resolution", o->occupancy_resolution,
                  "OctoMap leaf, m (default 0.5; 0 = none)")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_flag("--keep-isolated", o->keep_isolated, "do not remove isolated (dust) points");
  cmd->add_flag("--fixed-isolated-radius", o->fixed_isolated_radius,
                "isolated points: 4 neighbours within 0.5 m, whatever the input's spacing "
                "(default: the radius grows with the measured spacing of a sparse map)");
  cmd->add_option("--index-seed", o->index_seed,
                  "seed of the FPFH index's randomized kd-trees (default 1; recorded in the "
                  "package: the same input, options and seed give the same bytes)");
  cmd->add_option("-o,--output", o->output, "map package to write (.adm)")->required();
  cmd->callback([o] {
    const int rc = run_pack(*o);
    if (rc != ok) throw CLI::RuntimeError(rc);
  });
}

}  // namespace adit::map_tools
