#pragma once
// The maps a server answers for, behind a small interface of its own: a name, a
// version (the package checksum), a JSON description and a localize function. The
// real entries wrap a map package and a Localizer (map_loader.hpp); tests may supply
// their own localize function to exercise the HTTP layer.

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "adit/cloud.hpp"
#include "adit/localize/localizer.hpp"
#include "adit/localize/result.hpp"
#include "adit/trajectory.hpp"
#include "map_cloud.hpp"

namespace adit::server {

using LocalizeFn = std::function<localize::LocalizationResult(
    const PointCloud& scan, const Trajectory& trajectory, const localize::LocalizeOptions&)>;

struct MapEntry {
  std::string name;
  std::string version;  ///< package checksum; every response about this map names it
  nlohmann::json info;  ///< CRS, origin, bounds, counts, build parameters (GET /v1/maps/{map})
  LocalizeFn localize;  ///< const and thread-safe (Localizer::localize)
  MapPoints cloud;      ///< the points the web viewer draws (may be empty)
};

class MapRegistry {
 public:
  /// Throws std::invalid_argument on a duplicate name, an empty version or no localize.
  void add(MapEntry entry);
  /// nullptr when no map has that name.
  const MapEntry* find(const std::string& name) const;
  std::vector<const MapEntry*> all() const;  ///< by name
  std::size_t size() const { return maps_.size(); }

 private:
  std::map<std::string, std::shared_ptr<const MapEntry>> maps_;
};

}  // namespace adit::server
