#include "zones_json.hpp"

#include <cmath>

namespace adit::map::detail {

namespace {

nlohmann::json ring_json(const std::vector<Eigen::Vector2d>& ring) {
  nlohmann::json r = nlohmann::json::array();
  for (const auto& v : ring) r.push_back({v.x(), v.y()});
  return r;
}

std::vector<Eigen::Vector2d> ring_of(const nlohmann::json& j) {
  if (!j.is_array()) throw ZoneError("zone ring is not an array");
  std::vector<Eigen::Vector2d> ring;
  for (const auto& v : j) {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      throw ZoneError("zone vertex is not [E, N]");
    ring.emplace_back(v[0].get<double>(), v[1].get<double>());
  }
  return ring;
}

nlohmann::json height(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

double height_of(const nlohmann::json& j, const char* key, double fallback) {
  if (!j.contains(key) || j[key].is_null()) return fallback;
  if (!j[key].is_number()) throw ZoneError(std::string("zone ") + key + " is not a number");
  return j[key].get<double>();
}

}  // namespace

nlohmann::json zones_to_json(const std::vector<Zone>& zones) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& z : zones) {
    nlohmann::json holes = nlohmann::json::array();
    for (const auto& h : z.holes) holes.push_back(ring_json(h));
    out.push_back({{"name", z.name},
                   {"zmin", height(z.zmin)},
                   {"zmax", height(z.zmax)},
                   {"outline", ring_json(z.outline)},
                   {"holes", holes}});
  }
  return out;
}

std::vector<Zone> zones_from_json(const nlohmann::json& j) {
  if (!j.is_array()) throw ZoneError("zones is not an array");
  std::vector<Zone> zones;
  for (const auto& e : j) {
    if (!e.is_object() || !e.contains("name") || !e["name"].is_string() || !e.contains("outline"))
      throw ZoneError("zone entry lacks name or outline");
    Zone z;
    z.name = e["name"].get<std::string>();
    z.zmin = height_of(e, "zmin", z.zmin);
    z.zmax = height_of(e, "zmax", z.zmax);
    z.outline = ring_of(e["outline"]);
    if (e.contains("holes")) {
      if (!e["holes"].is_array()) throw ZoneError("zone holes is not an array");
      for (const auto& h : e["holes"]) z.holes.push_back(ring_of(h));
    }
    zones.push_back(std::move(z));
  }
  validate_zones(zones);
  return zones;
}

}  // namespace adit::map::detail
