#include "map_registry.hpp"

#include <stdexcept>

namespace adit::server {

void MapRegistry::add(MapEntry entry) {
  if (entry.name.empty()) throw std::invalid_argument("a map needs a name");
  if (entry.version.empty()) {
    throw std::invalid_argument("map '" + entry.name + "' has no version (checksum)");
  }
  if (!entry.localize) throw std::invalid_argument("map '" + entry.name + "' cannot localize");
  if (maps_.count(entry.name) != 0) {
    throw std::invalid_argument("map '" + entry.name + "' is registered twice");
  }
  const std::string name = entry.name;
  maps_.emplace(name, std::make_shared<const MapEntry>(std::move(entry)));
}

const MapEntry* MapRegistry::find(const std::string& name) const {
  const auto it = maps_.find(name);
  return it == maps_.end() ? nullptr : it->second.get();
}

std::vector<const MapEntry*> MapRegistry::all() const {
  std::vector<const MapEntry*> out;
  out.reserve(maps_.size());
  for (const auto& [name, entry] : maps_) out.push_back(entry.get());
  return out;
}

}  // namespace adit::server
