#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <ostream>

#include "adit/geo/wkt.hpp"
#include "adit/io/atomic_write.hpp"
#include "adit/io/write.hpp"
#include "adit/map/crc32c.hpp"
#include "package_format.hpp"
#include "zones_json.hpp"

namespace adit::map {

namespace {

using detail::DType;
using detail::SectionEntry;

struct Section {
  const char* name;
  DType dtype;
  std::uint32_t components;
  std::uint64_t count;
  std::span<const std::byte> bytes;
};

template <typename T>
std::span<const std::byte> as_bytes(const std::vector<T>& v) {
  return std::as_bytes(std::span<const T>(v));
}

nlohmann::json parse_object(const std::string& text, const char* what) {
  try {
    auto j = nlohmann::json::parse(text);
    if (!j.is_object()) throw PackageError(std::string(what) + " must be a JSON object");
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw PackageError(std::string(what) + " is not valid JSON: " + e.what());
  }
}

nlohmann::json box_json(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
}

void check_contents(const MapContents& c) {
  const std::size_t n = c.points.size();
  if (c.normals.size() != n)
    throw PackageError("map contents: " + std::to_string(c.normals.size()) + " normals for " +
                       std::to_string(n) + " points");
  if (static_cast<std::size_t>(c.features.cols()) != n)
    throw PackageError("map contents: " + std::to_string(c.features.cols()) +
                       " FPFH descriptors for " + std::to_string(n) + " points");
  if (!c.origin.allFinite()) throw PackageError("map contents: origin is not finite");
  for (const auto& p : c.points)
    if (!p.allFinite()) throw PackageError("map contents: a point is not finite");
  for (const auto& p : c.viewpoints)
    if (!p.allFinite()) throw PackageError("map contents: a viewpoint is not finite");
  try {
    validate_zones(c.zones);
  } catch (const ZoneError& e) {
    throw PackageError(std::string("map contents: ") + e.what());
  }
}

geo::Crs parse_crs(const std::string& code) {
  try {
    return geo::Crs::parse(code);
  } catch (const geo::CrsError& e) {
    throw PackageError(std::string("map contents: ") + e.what());
  }
}

// The FPFH index, built here once so that a loader restores it instead of building it (empty
// when the contents ask for none or have no valid descriptor).
std::vector<std::uint8_t> feature_index_bytes(const MapContents& c) {
  const auto valid = detail::valid_features(c.features);
  if (!c.feature_index || std::find(valid.begin(), valid.end(), 1) == valid.end()) return {};
  try {
    return registration::FeatureIndex(c.features, valid, *c.feature_index).serialize();
  } catch (const std::invalid_argument& e) {
    throw PackageError(std::string("map contents: FPFH index: ") + e.what());
  }
}

std::string header_json(const MapContents& c, const geo::Crs& crs, bool has_index) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& p : c.points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  nlohmann::json j;
  j["format"] = "adit-map";
  j["format_version"] = kFormatVersion;
  j["crs"] = {
      {"code", crs.code()}, {"name", crs.name()}, {"epsg", crs.epsg()}, {"wkt", geo::to_wkt(crs)}};
  j["origin"] = {c.origin.x(), c.origin.y(), c.origin.z()};
  j["counts"] = {{"points", c.points.size()},
                 {"viewpoints", c.viewpoints.size()},
                 {"occupancy_bytes", c.occupancy.size()},
                 {"zones", c.zones.size()}};
  if (!c.points.empty())
    j["bounds"] = {{"map", box_json(lo, hi)}, {"grid", box_json(lo + c.origin, hi + c.origin)}};
  j["build"] = parse_object(c.build_json, "build parameters");
  j["provenance"] = parse_object(c.provenance_json, "provenance");
  j["zones"] = detail::zones_to_json(c.zones);
  if (has_index) j["feature_index"] = detail::index_config_json(*c.feature_index);
  return j.dump();
}

// Layout: header | table | JSON | sections | footer, each start aligned to 64.
struct Layout {
  detail::FileHeader header{};
  std::vector<SectionEntry> table;
  std::uint64_t end = 0;  ///< where the footer starts
};

Layout lay_out(const std::vector<Section>& sections, const std::string& json) {
  Layout l;
  detail::FileHeader& h = l.header;
  std::memcpy(h.magic, detail::kMagic, sizeof h.magic);
  h.version = kFormatVersion;
  h.header_bytes = sizeof h;
  h.section_count = static_cast<std::uint32_t>(sections.size());
  h.table_offset = sizeof h;
  h.json_offset = detail::align_up(h.table_offset + sections.size() * sizeof(SectionEntry));
  h.json_size = json.size();
  l.table.resize(sections.size());
  std::uint64_t offset = detail::align_up(h.json_offset + h.json_size);
  for (std::size_t i = 0; i < sections.size(); ++i) {
    SectionEntry& e = l.table[i];
    std::strncpy(e.name, sections[i].name, sizeof e.name - 1);
    e.dtype = static_cast<std::uint32_t>(sections[i].dtype);
    e.components = sections[i].components;
    e.count = sections[i].count;
    e.offset = offset;
    e.size = sections[i].bytes.size();
    e.crc = crc32c(sections[i].bytes);
    offset = detail::align_up(offset + e.size);
  }
  l.end = offset;
  h.file_size = offset + sizeof(detail::Footer);
  h.table_crc = crc32c(std::as_bytes(std::span<const SectionEntry>(l.table)));
  h.json_crc = crc32c(std::as_bytes(std::span<const char>(json.data(), json.size())));
  h.header_crc = crc32c(std::as_bytes(std::span<const detail::FileHeader>(&h, 1))
                            .first(offsetof(detail::FileHeader, header_crc)));
  return l;
}

// The file as laid out, with its footer (the CRC of all before it), to `out`.
void put_file(std::ostream& out, const Layout& l, const std::string& json,
              const std::vector<Section>& sections) {
  std::uint32_t file_crc = 0;
  std::uint64_t written = 0;
  const auto put = [&](std::span<const std::byte> b) {
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    file_crc = crc32c(b, file_crc);
    written += b.size();
  };
  const std::array<std::byte, detail::kAlign> zeros{};
  const auto pad_to = [&](std::uint64_t target) {
    while (written < target)
      put(std::span<const std::byte>(zeros).first(
          std::min<std::uint64_t>(target - written, zeros.size())));
  };
  put(std::as_bytes(std::span<const detail::FileHeader>(&l.header, 1)));
  put(std::as_bytes(std::span<const SectionEntry>(l.table)));
  pad_to(l.header.json_offset);
  put(std::as_bytes(std::span<const char>(json.data(), json.size())));
  for (std::size_t i = 0; i < sections.size(); ++i) {
    pad_to(l.table[i].offset);
    put(sections[i].bytes);
  }
  pad_to(l.end);
  detail::Footer f{};
  std::memcpy(f.magic, detail::kEndMagic, sizeof f.magic);
  f.file_crc = file_crc;
  f.footer_crc = crc32c(std::as_bytes(std::span<const detail::Footer>(&f, 1))
                            .first(offsetof(detail::Footer, footer_crc)));
  out.write(reinterpret_cast<const char*>(&f), sizeof f);
}

}  // namespace

void write_package(const std::filesystem::path& path, const MapContents& c) {
  check_contents(c);
  const geo::Crs crs = parse_crs(c.crs);
  const std::vector<std::uint8_t> index_bytes = feature_index_bytes(c);
  static_assert(sizeof(Eigen::Vector3f) == 12);
  const std::vector<Section> sections{
      {"points", DType::f32, 3, c.points.size(), as_bytes(c.points)},
      {"normals", DType::f32, 3, c.normals.size(), as_bytes(c.normals)},
      {"fpfh", DType::f32, static_cast<std::uint32_t>(registration::kFpfhBins),
       static_cast<std::uint64_t>(c.features.cols()),
       std::as_bytes(
           std::span<const float>(c.features.data(), static_cast<std::size_t>(c.features.size())))},
      {"viewpoints", DType::f32, 3, c.viewpoints.size(), as_bytes(c.viewpoints)},
      {"occupancy", DType::u8, 1, c.occupancy.size(), std::span<const std::byte>(c.occupancy)},
      {"fpfh_index", DType::u8, 1, index_bytes.size(), as_bytes(index_bytes)},
  };
  const std::string json = header_json(c, crs, !index_bytes.empty());
  const Layout layout = lay_out(sections, json);

  // Crash-safe: beside the target, flushed to disk, renamed over it once complete.
  try {
    io::write_atomically(path, [&](std::ostream& out) { put_file(out, layout, json, sections); });
  } catch (const io::WriteError& e) {
    throw PackageError(e.what());
  }
}

}  // namespace adit::map
