#include "adit/map/zones.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

namespace adit::map {

namespace {

// Even-odd ray casting.
bool inside_ring(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

bool to_number(std::string_view s, double& v) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(v);
}

void drop_closing_vertex(std::vector<Eigen::Vector2d>& ring) {
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
}

std::vector<Eigen::Vector2d> ring_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw ZoneError(where + ": a polygon ring must be an array of positions");
  std::vector<Eigen::Vector2d> ring;
  for (const auto& pos : j) {
    if (!pos.is_array() || pos.size() < 2 || !pos[0].is_number() || !pos[1].is_number())
      throw ZoneError(where + ": a position must be [E, N]");
    ring.emplace_back(pos[0].get<double>(), pos[1].get<double>());
  }
  drop_closing_vertex(ring);
  return ring;
}

double height_property(const nlohmann::json& props, const char* key, double fallback,
                       const std::string& where) {
  if (!props.contains(key) || props[key].is_null()) return fallback;
  if (!props[key].is_number())
    throw ZoneError(where + ": property " + key + " must be a number (m)");
  return props[key].get<double>();
}

std::vector<Zone> parse_geojson(std::string_view text, const std::string& name) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw ZoneError(name + ": not valid JSON: " + e.what());
  }
  std::vector<nlohmann::json> features;
  const std::string type = doc.value("type", "");
  if (type == "FeatureCollection" && doc.contains("features") && doc["features"].is_array()) {
    for (const auto& f : doc["features"]) features.push_back(f);
  } else if (type == "Feature") {
    features.push_back(doc);
  } else {
    throw ZoneError(name + ": expected a GeoJSON FeatureCollection or Feature");
  }
  std::vector<Zone> zones;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const auto& f = features[i];
    const std::string where = name + ": feature " + std::to_string(i);
    if (!f.is_object() || !f.contains("geometry") || !f["geometry"].is_object())
      throw ZoneError(where + ": no geometry");
    const auto& g = f["geometry"];
    if (g.value("type", "") != "Polygon" || !g.contains("coordinates") ||
        !g["coordinates"].is_array() || g["coordinates"].empty())
      throw ZoneError(where + ": geometry must be a Polygon (MultiPolygon: one feature each)");
    const nlohmann::json props = f.contains("properties") && f["properties"].is_object()
                                     ? f["properties"]
                                     : nlohmann::json::object();
    Zone z;
    if (!props.contains("name") || !props["name"].is_string())
      throw ZoneError(where + ": properties.name (a string) is required");
    z.name = props["name"].get<std::string>();
    z.zmin = height_property(props, "zmin", z.zmin, where);
    z.zmax = height_property(props, "zmax", z.zmax, where);
    const auto& rings = g["coordinates"];
    z.outline = ring_from_json(rings[0], where);
    for (std::size_t r = 1; r < rings.size(); ++r)
      z.holes.push_back(ring_from_json(rings[r], where));
    zones.push_back(std::move(z));
  }
  return zones;
}

std::vector<Zone> parse_csv(std::string_view text, const std::string& name) {
  std::vector<Zone> zones;
  std::size_t pos = 0, line_no = 0;
  bool first = true;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string_view> cells;
    for (std::size_t p = 0;;) {
      const std::size_t c = line.find(',', p);
      cells.push_back(trim(line.substr(p, c == std::string_view::npos ? c : c - p)));
      if (c == std::string_view::npos) break;
      p = c + 1;
    }
    const std::string where = name + ":" + std::to_string(line_no);
    double e = 0.0, n = 0.0;
    if (first && cells.size() >= 2 && !to_number(cells[1], e)) {
      first = false;
      continue;  // header
    }
    first = false;
    if (cells.size() != 5)
      throw ZoneError(where + ": expected name,E,N,zmin,zmax (" + std::to_string(cells.size()) +
                      " columns)");
    if (!to_number(cells[1], e) || !to_number(cells[2], n))
      throw ZoneError(where + ": E and N must be numbers");
    double zmin = -std::numeric_limits<double>::infinity();
    double zmax = std::numeric_limits<double>::infinity();
    if (!cells[3].empty() && !to_number(cells[3], zmin)) throw ZoneError(where + ": bad zmin");
    if (!cells[4].empty() && !to_number(cells[4], zmax)) throw ZoneError(where + ": bad zmax");
    const std::string zname(cells[0]);
    if (zones.empty() || zones.back().name != zname) {
      for (const auto& z : zones) {
        if (z.name == zname)
          throw ZoneError(where + ": zone '" + zname + "' continues after another zone began");
      }
      Zone z;
      z.name = zname;
      z.zmin = zmin;
      z.zmax = zmax;
      zones.push_back(std::move(z));
    } else if (zones.back().zmin != zmin || zones.back().zmax != zmax) {
      throw ZoneError(where + ": zone '" + zname + "' changes its zmin/zmax between vertices");
    }
    zones.back().outline.emplace_back(e, n);
  }
  for (auto& z : zones) drop_closing_vertex(z.outline);
  return zones;
}

void validate_ring(const std::vector<Eigen::Vector2d>& ring, const std::string& what) {
  std::set<std::pair<double, double>> distinct;
  for (const auto& v : ring) {
    if (!v.allFinite()) throw ZoneError(what + " has a non-finite vertex");
    distinct.emplace(v.x(), v.y());
  }
  if (distinct.size() < 3) throw ZoneError(what + " needs at least 3 distinct vertices");
}

}  // namespace

bool contains(const Zone& zone, const Eigen::Vector3d& grid) {
  if (!(grid.z() >= zone.zmin && grid.z() <= zone.zmax)) return false;
  const Eigen::Vector2d p = grid.head<2>();
  if (zone.outline.size() < 3 || !inside_ring(zone.outline, p)) return false;
  for (const auto& h : zone.holes)
    if (h.size() >= 3 && inside_ring(h, p)) return false;
  return true;
}

void validate_zones(const std::vector<Zone>& zones) {
  std::set<std::string> names;
  for (const auto& z : zones) {
    if (z.name.empty()) throw ZoneError("a zone has an empty name");
    if (!names.insert(z.name).second) throw ZoneError("zone name '" + z.name + "' appears twice");
    validate_ring(z.outline, "zone '" + z.name + "'");
    for (const auto& h : z.holes) validate_ring(h, "a hole of zone '" + z.name + "'");
    if (std::isnan(z.zmin) || std::isnan(z.zmax) || z.zmin > z.zmax)
      throw ZoneError("zone '" + z.name + "': zmin must not exceed zmax");
  }
}

std::vector<Zone> parse_zones(std::string_view text, const std::string& name) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) throw ZoneError(name + ": empty zone file");
  std::vector<Zone> zones = text[first] == '{' ? parse_geojson(text, name) : parse_csv(text, name);
  if (zones.empty()) throw ZoneError(name + ": no zones");
  try {
    validate_zones(zones);
  } catch (const ZoneError& e) {
    throw ZoneError(name + ": " + e.what());
  }
  return zones;
}

}  // namespace adit::map
