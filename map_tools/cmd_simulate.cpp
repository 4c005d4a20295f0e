// adit-map simulate --preset NAME --seed N --out DIR: a simulated mine with a mapping run,
// the map in the mapping frame and the grid, control points and local sections with
// exact ground truth, described by DIR/manifest.json.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "adit/sim/presets.hpp"
#include "adit/sim/scenario.hpp"
#include "adit/sim/sensor.hpp"
#include "commands.hpp"

namespace adit::map_tools {
namespace {

std::string catalogue() {
  std::ostringstream s;
  s << "\nPresets:\n";
  for (const auto& p : sim::presets()) s << "  " << p.name << " - " << p.description << "\n";
  s << "Sensors:\n";
  for (const auto& x : sim::sensors()) s << "  " << x.name << " - " << x.description << "\n";
  return s.str();
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto cfg = std::make_shared<sim::ScenarioConfig>();
  auto out = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand(
      "simulate",
      "Simulate a mine: mapping run, map cloud (mapping frame and grid), ground control points, "
      "local sections per sensor with exact ground truth, and manifest.json.");
  cmd->footer(catalogue());
  cmd->add_option("--preset", cfg->preset, "mine preset (see below)")->capture_default_str();
  cmd->add_option("--seed", cfg->seed, "random seed; same preset and seed give identical files")
      ->capture_default_str();
  cmd->add_option("--out", *out, "output folder (created)")->required();
  cmd->add_option("--sensors", cfg->sensors, "sensors for the sections")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--lengths", cfg->lengths_m, "section lengths, m")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--sections", cfg->sections,
                  "number of map sections (0: one per sensor and length), cycling sensors")
      ->capture_default_str();
  cmd->add_option("--negatives", cfg->negative_sections, "sections on drifts not in the map")
      ->capture_default_str();
  cmd->add_option("--raw-frames", cfg->raw_frames,
                  "sections that get raw frames and IMU: all, none, or one section id")
      ->capture_default_str();
  cmd->add_flag("--mapping-raw", cfg->mapping_raw,
                "also write every mapping-run frame and the mapping IMU (large)");
  cmd->add_option("--map-voxel", cfg->map_voxel_m, "map cloud spacing, m")->capture_default_str();
  cmd->add_option("--range-noise", cfg->range_sigma_m,
                  "every sensor's range noise, m (1 sigma; mapping run included; default: each "
                  "sensor's own, VLP-16 0.02, ZEB-REVO 0.015, iPad 0.01)");
  cmd->add_option("--local-voxel", cfg->local_voxel_m, "local cloud spacing, m (0: every point)")
      ->capture_default_str();
  cmd->add_option("--resolution", cfg->mesh.resolution_m, "mine mesh resolution, m")
      ->capture_default_str();
  cmd->add_option("--gcps", cfg->gcp_count, "ground control points")->capture_default_str();
  cmd->add_option("--excavation", cfg->excavation_m,
                  "the map predates new excavation: every dead-end heading advanced this many "
                  "m since the mapping run; map sections are taken across the old faces")
      ->capture_default_str();
  cmd->add_option("--threads", cfg->num_threads, "worker threads")->capture_default_str();
  auto no_dust = std::make_shared<bool>(false);
  auto no_movers = std::make_shared<bool>(false);
  cmd->add_flag("--no-dust", *no_dust, "no mist or dust clouds");
  cmd->add_flag("--no-movers", *no_movers, "no people or vehicles in the sections");
  cmd->add_flag("--quiet", *quiet, "no progress output");
  cmd->callback([cfg, out, quiet, no_dust, no_movers] {
    cfg->dust = !*no_dust;
    cfg->movers = !*no_movers;
    const auto t0 = std::chrono::steady_clock::now();
    std::string last;
    const sim::ProgressFn progress = [&](const std::string& stage, std::size_t done,
                                         std::size_t total) {
      if (*quiet) return;
      if (stage != last) {
        if (!last.empty()) std::cerr << '\n';
        last = stage;
      }
      std::fprintf(stderr, "\r  %-28s %6zu / %-6zu", stage.c_str(), done, total);
    };
    const sim::ScenarioSummary s = sim::generate_scenario(*cfg, *out, progress);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!*quiet) std::cerr << '\n';
    std::printf(
        "%s: %zu triangles, mapping route %.0f m, map %zu points, %zu sections, %.1f M rays, %.1f "
        "s\n",
        s.manifest.string().c_str(), s.triangles, s.mapping_length_m, s.map_points, s.sections,
        s.rays / 1e6, secs);
  });
}

}  // namespace adit::map_tools
