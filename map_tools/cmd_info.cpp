// adit-map info CLOUD...: what a point cloud file holds, read by Adit's own readers.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "adit/fixed.hpp"
#include "adit/io/read.hpp"
#include "commands.hpp"

namespace adit::map_tools {
namespace {

struct InfoOptions {
  std::vector<std::string> files;
  std::string format;  // empty: detect
  bool json = false;
};

using adit::fixed;

nlohmann::json describe(const std::string& file, const io::ReadResult& r, double seconds) {
  const Bounds b = bounds(r.cloud);
  nlohmann::json j{{"file", file},
                   {"format", io::format_name(r.format)},
                   {"encoding", r.encoding},
                   {"points", r.cloud.size()},
                   {"declared_points", r.declared_points},
                   {"dropped_nonfinite", r.dropped_nonfinite},
                   {"fields", r.fields},
                   {"origin", {r.cloud.origin.x(), r.cloud.origin.y(), r.cloud.origin.z()}},
                   {"read_seconds", seconds}};
  if (b.valid()) {
    j["bounds"] = {{"min", {b.min.x(), b.min.y(), b.min.z()}},
                   {"max", {b.max.x(), b.max.y(), b.max.z()}}};
  }
  j["crs"] = nullptr;
  if (!r.cloud.crs.empty()) j["crs"] = {{"epsg", r.cloud.crs.epsg}, {"wkt", r.cloud.crs.wkt}};
  return j;
}

void print_text(const nlohmann::json& j, const io::ReadResult& r) {
  std::cout << j["file"].get<std::string>() << '\n'
            << "  format      " << j["format"].get<std::string>() << " ("
            << j["encoding"].get<std::string>() << ")\n"
            << "  points      " << r.cloud.size();
  if (r.declared_points != r.cloud.size())
    std::cout << " (header states " << r.declared_points << ")";
  std::cout << '\n';
  if (r.dropped_nonfinite)
    std::cout << "  dropped     " << r.dropped_nonfinite << " points with NaN/Inf coordinates\n";
  std::cout << "  fields     ";
  for (const auto& f : r.fields) std::cout << ' ' << f;
  std::cout << '\n';
  const Bounds b = bounds(r.cloud);
  if (b.valid()) {
    for (int a = 0; a < 3; ++a)
      std::cout << "  "
                << "xyz"[a] << "           " << fixed(b.min[a], 4) << " .. " << fixed(b.max[a], 4)
                << "  (extent " << fixed(b.max[a] - b.min[a], 4) << " m)\n";
  }
  if (r.cloud.crs.empty()) {
    std::cout << "  crs         none in file\n";
  } else {
    std::cout << "  crs         ";
    if (r.cloud.crs.epsg) std::cout << "EPSG:" << r.cloud.crs.epsg << ' ';
    if (!r.cloud.crs.wkt.empty()) std::cout << r.cloud.crs.wkt.substr(0, 72);
    std::cout << '\n';
  }
  std::cout << "  read time   " << fixed(j["read_seconds"].get<double>() * 1e3, 1) << " ms\n";
}

int run_info(const InfoOptions& o) {
  std::optional<io::Format> format;
  if (!o.format.empty()) {
    format = io::parse_format(o.format);
    if (!format) throw CLI::ValidationError("--format", "unknown format '" + o.format + "'");
  }
  nlohmann::json all = nlohmann::json::array();
  int status = ok;
  for (const auto& file : o.files) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const io::ReadResult r = io::read_cloud(file, format);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto j = describe(file, r, s);
      if (o.json)
        all.push_back(j);
      else
        print_text(j, r);
    } catch (const io::ReadError& e) {
      // Keep going through the other files; report this one and fail at the end.
      std::cerr << "adit-map info: error: " << e.what() << '\n';
      if (o.json) all.push_back({{"file", file}, {"error", e.what()}});
      status = usage;
    }
  }
  if (o.json) std::cout << all.dump(2) << '\n';
  return status;
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto opts = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand(
      "info",
      "Read point cloud files (PCD, PLY, LAS 1.2-1.4, XYZ/CSV) and print their format, point "
      "count, fields, bounds in full double precision, CRS and read time.");
  cmd->add_option("files", opts->files, "point cloud files")->required()->check(CLI::ExistingFile);
  cmd->add_option("--format", opts->format,
                  "override format detection: pcd, ply, las, xyz (csv, txt, pts)");
  cmd->add_flag("--json", opts->json, "print a JSON array instead of text");
  cmd->callback([opts] {
    const int rc = run_info(*opts);
    if (rc != ok) throw CLI::RuntimeError(rc);
  });
}

}  // namespace adit::map_tools
