#include "las_crs.hpp"

#include <cctype>
#include <charconv>

#include "byte_reader.hpp"
#include "las_layout.hpp"

namespace adit::io::detail::las {

namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

// Parses `"EPSG", "5186"` or `"EPSG",5186` starting at `s[i]`; 0 when it is not that.
int parse_authority(std::string_view s, std::size_t i) {
  auto skip = [&] {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  };
  skip();
  if (i >= s.size() || s[i] != '"') return 0;
  const auto close = s.find('"', i + 1);
  if (close == std::string_view::npos) return 0;
  if (!iequals(s.substr(i + 1, close - i - 1), "EPSG")) return 0;
  i = close + 1;
  skip();
  if (i >= s.size() || s[i] != ',') return 0;
  ++i;
  skip();
  if (i < s.size() && s[i] == '"') ++i;
  int code = 0;
  const auto [end, ec] = std::from_chars(s.data() + i, s.data() + s.size(), code);
  if (ec != std::errc() || end == s.data() + i || code <= 0) return 0;
  return code;
}

}  // namespace

int epsg_from_wkt(std::string_view wkt) {
  int found = 0;
  for (std::string_view key : {std::string_view("AUTHORITY["), std::string_view("ID[")}) {
    std::size_t best = std::string_view::npos;
    int code = 0;
    for (auto p = wkt.find(key); p != std::string_view::npos; p = wkt.find(key, p + 1)) {
      // "ID[" must not be the tail of another keyword (e.g. "GRID[").
      if (key.size() == 3 && p > 0 && std::isalpha(static_cast<unsigned char>(wkt[p - 1])))
        continue;
      if (const int c = parse_authority(wkt, p + key.size())) {
        best = p;
        code = c;
      }
    }
    if (best != std::string_view::npos) {
      found = code;
      break;  // WKT1 AUTHORITY takes precedence; WKT2 has ID instead
    }
  }
  return found;
}

void CrsRecords::add(std::uint16_t record_id, std::span<const std::byte> payload,
                     const std::string& name) {
  if (record_id == kOgcWkt) {
    std::string_view text = as_chars(payload);
    const auto nul = text.find('\0');
    if (nul != std::string_view::npos) text = text.substr(0, nul);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
      text.remove_suffix(1);
    wkt = std::string(text);
    return;
  }
  if (record_id != kGeoKeyDirectory) return;
  ByteReader r(payload, name);
  // Header: KeyDirectoryVersion, KeyRevision, MinorRevision, NumberOfKeys.
  r.require(8, "LAS GeoKeyDirectory header");
  r.read<std::uint16_t>("GeoKeyDirectory version");
  r.read<std::uint16_t>("GeoKeyDirectory revision");
  r.read<std::uint16_t>("GeoKeyDirectory minor revision");
  const std::size_t keys = r.read<std::uint16_t>("GeoKeyDirectory key count");
  if (keys * 8 > r.remaining())
    fail(name, "LAS GeoKeyDirectory states " + std::to_string(keys) +
                   " keys but its record holds " + std::to_string(r.remaining() / 8));
  int projected = 0, geographic = 0;
  for (std::size_t k = 0; k < keys; ++k) {
    const auto id = r.read<std::uint16_t>("GeoKey id");
    const auto location = r.read<std::uint16_t>("GeoKey location");
    r.read<std::uint16_t>("GeoKey count");
    const auto value = r.read<std::uint16_t>("GeoKey value");
    // Location 0: the value is the code itself. 0 = undefined, 32767 = user-defined.
    if (location != 0 || value == 0 || value == 32767) continue;
    if (id == kProjectedCsType) projected = value;
    if (id == kGeographicType) geographic = value;
  }
  geotiff_epsg = projected != 0 ? projected : geographic;
}

CrsTag CrsRecords::combine(bool wkt_flag) const {
  CrsTag tag;
  tag.wkt = wkt;
  const int from_wkt = epsg_from_wkt(wkt);
  if (wkt_flag)
    tag.epsg = from_wkt != 0 ? from_wkt : geotiff_epsg;
  else
    tag.epsg = geotiff_epsg != 0 ? geotiff_epsg : from_wkt;
  return tag;
}

std::vector<std::uint16_t> geokey_directory(int epsg) {
  const bool geographic = epsg >= 4000 && epsg < 5000;
  std::vector<std::uint16_t> keys = {1, 1, 0, 0};
  auto key = [&](std::uint16_t id, std::uint16_t value) {
    keys.insert(keys.end(), {id, 0, 1, value});
    ++keys[3];
  };
  key(kGtModelType, geographic ? 2 : 1);  // ModelTypeGeographic / ModelTypeProjected
  key(kGtRasterType, 1);                  // RasterPixelIsArea
  if (geographic) {
    key(kGeographicType, static_cast<std::uint16_t>(epsg));
  } else {
    key(kProjectedCsType, static_cast<std::uint16_t>(epsg));
    key(kProjLinearUnits, 9001);  // metre
  }
  return keys;
}

}  // namespace adit::io::detail::las
