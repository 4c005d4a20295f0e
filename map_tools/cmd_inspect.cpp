// adit-map inspect MAP [--verify] [--json]: what a map package holds.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "adit/fixed.hpp"
#include "adit/map/package.hpp"
#include "commands.hpp"

namespace adit::map_tools {
namespace {

struct InspectOptions {
  std::string map;
  bool verify = false;
  bool json = false;
};

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", v);
  return buf;
}

using adit::fixed;

std::string range(const nlohmann::json& box, int axis) {
  return fixed(box["min"][axis].get<double>(), 3) + " .. " +
         fixed(box["max"][axis].get<double>(), 3);
}

// Every section's checksum against its stored one.
nlohmann::json verify_checksums(const std::string& map, bool& all_ok) {
  nlohmann::json checks = nlohmann::json::array();
  all_ok = true;
  for (const auto& c : map::verify_package(map)) {
    checks.push_back({{"what", c.what},
                      {"stored", hex(c.stored)},
                      {"computed", hex(c.computed)},
                      {"ok", c.ok()}});
    all_ok = all_ok && c.ok();
  }
  return checks;
}

void print_failed_checks(const InspectOptions& o, const nlohmann::json& checks) {
  if (o.json) {
    std::cout << nlohmann::json{{"file", o.map}, {"verified", false}, {"checksums", checks}}.dump(2)
              << '\n';
    return;
  }
  for (const auto& c : checks)
    std::cout << "  " << (c["ok"].get<bool>() ? "ok      " : "MISMATCH") << "  "
              << c["what"].get<std::string>() << "  stored " << c["stored"].get<std::string>()
              << " computed " << c["computed"].get<std::string>() << '\n';
}

nlohmann::json sections_json(const map::MapPackage& m) {
  nlohmann::json sections = nlohmann::json::array();
  for (const auto& s : m.sections())
    sections.push_back({{"name", s.name},
                        {"type", s.type},
                        {"components", s.components},
                        {"count", s.count},
                        {"offset", s.offset},
                        {"bytes", s.size},
                        {"crc32c", hex(s.crc)}});
  return sections;
}

// The measured surface (spacing and noise) the package records.
void print_surface(const nlohmann::json& h) {
  if (!h.contains("build") || !h["build"].contains("surface")) {
    std::cout << "  noise       not recorded (packed before adit-map measured it): the "
                 "Localizer measures it at load; re-pack to record it\n";
    return;
  }
  const auto& sf = h["build"]["surface"];
  auto mm = [&](const char* k) { return fixed(1e3 * sf.value(k, 0.0), 1) + " mm"; };
  std::cout << "  spacing     input " << mm("input_spacing_m") << " median, "
            << mm("input_spacing_p90_m") << " p90; at " << fixed(sf.value("cell", 0.0), 2)
            << " m cells " << mm("spacing_m") << "\n"
            << "  noise       " << mm("noise_m") << " (robust sigma about local planes of "
            << fixed(sf.value("radius_m", 0.0), 2) << " m; |r| p90 " << mm("noise_p90_m") << ", "
            << sf.value("noise_samples", 0) << " samples)\n";
}

void print_text(const InspectOptions& o, const map::MapPackage& m, const nlohmann::json& h,
                double load_s, std::size_t checks) {
  std::cout << o.map << '\n'
            << "  format      adit-map version " << m.format_version() << ", map version "
            << m.version_hex() << ", " << m.file_size() << " bytes\n"
            << "  crs         " << m.crs().code() << " (" << m.crs().name() << ")\n"
            << "  origin      E " << fixed(m.origin().x(), 3) << "  N " << fixed(m.origin().y(), 3)
            << "  H " << fixed(m.origin().z(), 3) << '\n'
            << "  points      " << m.size() << " (viewpoints " << m.viewpoints().size() << ")\n";
  if (h.contains("bounds")) {
    for (int a = 0; a < 3; ++a)
      std::cout << "  grid "
                << "ENH"[a] << "      " << range(h["bounds"]["grid"], a) << '\n';
  }
  if (m.has_occupancy())
    std::cout << "  occupancy   OctoMap, " << m.occupancy_blob().size() << " bytes, "
              << fixed(m.occupancy_resolution(), 3) << " m leaves\n";
  std::cout << "  fpfh index  "
            << (m.feature_index_source() == map::IndexSource::restored ? "restored from the package"
                : m.feature_index_source() == map::IndexSource::built
                    ? "built at load (the package stores none)"
                    : "none (no valid descriptor)");
  if (h.contains("feature_index"))
    std::cout << " (" << h["feature_index"]["search"].get<std::string>() << ", "
              << h["feature_index"]["trees"] << " trees)";
  std::cout << '\n';
  print_surface(h);
  std::cout << "  zones       " << m.zones().size();
  for (const auto& z : m.zones()) std::cout << "  '" << z.name << "'";
  std::cout << "\n  build       " << h["build"].dump() << '\n'
            << "  provenance  " << h["provenance"].dump() << '\n'
            << "  sections\n";
  for (const auto& s : m.sections()) {
    char line[160];
    std::snprintf(line, sizeof line, "    %-11s %-3s x%-3u %10llu  %12llu bytes  crc %s\n",
                  s.name.c_str(), s.type.c_str(), s.components,
                  static_cast<unsigned long long>(s.count), static_cast<unsigned long long>(s.size),
                  hex(s.crc).c_str());
    std::cout << line;
  }
  std::cout << "  load time   " << fixed(load_s * 1e3, 1)
            << " ms (checksums, octree, point index, FPFH index)\n";
  if (o.verify) std::cout << "  verified    all " << checks << " checksums match\n";
}

int run_inspect(const InspectOptions& o) {
  // Verify first, so that a damaged file gets the full list of failed checksums.
  nlohmann::json checks = nlohmann::json::array();
  if (o.verify) {
    bool all_ok = true;
    checks = verify_checksums(o.map, all_ok);
    if (!all_ok) {
      print_failed_checks(o, checks);
      std::cerr << "adit-map inspect: " << o.map << ": checksum verification failed\n";
      return failure;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const map::MapPackage m(o.map);
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json h = nlohmann::json::parse(m.header_json());
  if (!o.json) {
    print_text(o, m, h, load_s, checks.size());
    return ok;
  }
  nlohmann::json j{{"file", o.map},
                   {"format_version", m.format_version()},
                   {"version_id", m.version_hex()},
                   {"file_bytes", m.file_size()},
                   {"load_seconds", load_s},
                   {"header", h},
                   {"sections", sections_json(m)}};
  if (o.verify) j["checksums"] = checks, j["verified"] = true;
  std::cout << j.dump(2) << '\n';
  return ok;
}

}  // namespace

void add_inspect_command(CLI::App& app) {
  auto o = std::make_shared<InspectOptions>();
  auto* cmd = app.add_subcommand(
      "inspect",
      "Print a map package's header, CRS, origin, bounds, counts, build parameters, zones, "
      "provenance and sections; --verify recomputes every checksum.");
  cmd->add_option("map", o->map, "map package (.adm)")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--verify", o->verify, "check every checksum and list the results");
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o] {
    const int rc = run_inspect(*o);
    if (rc != ok) throw CLI::RuntimeError(rc);
  });
}

}  // namespace adit::map_tools
