#include "map_loader.hpp"

#include <stdexcept>

#if defined(ADIT_SERVER_HAS_LOCALIZER)
#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "adit/map/package.hpp"
#endif

namespace adit::server {

#if defined(ADIT_SERVER_HAS_LOCALIZER)

MapEntry load_map(const MapSpec& spec, const localize::LocalizerConfig& config) {
  std::shared_ptr<const map::MapPackage> package;
  try {
    package = std::make_shared<const map::MapPackage>(spec.file);
  } catch (const std::exception& e) {
    throw std::runtime_error("map '" + spec.name + "': cannot load " + spec.file.string() + ": " +
                             e.what());
  }
  MapEntry entry;
  entry.name = spec.name;
  entry.version = package->version_hex();
  // GET /v1/maps/{map}: the package's JSON header (CRS, origin, counts, bounds, build
  // parameters, provenance, zones) plus where it came from.
  entry.info = nlohmann::json::parse(package->header_json());
  if (entry.info.contains("crs") && entry.info["crs"].is_object()) entry.info["crs"].erase("wkt");
  entry.info["file"] = spec.file.string();
  entry.info["file_size"] = package->file_size();
  entry.cloud = MapPoints{package->origin(), package->points(), package};
  auto localizer = std::make_shared<const localize::Localizer>(package, config);
  entry.localize = [localizer, name = spec.name](const PointCloud& scan,
                                                 const Trajectory& trajectory,
                                                 const localize::LocalizeOptions& options) {
    localize::LocalizationResult r = localizer->localize(scan, trajectory, options);
    r.map_name = name;
    return r;
  };
  return entry;
}

#else

MapEntry load_map(const MapSpec& spec, const localize::LocalizerConfig& /*config*/) {
  throw std::runtime_error("map '" + spec.name + "' (" + spec.file.string() +
                           "): this adit-server was built without the map and localize "
                           "components, so it cannot load map packages");
}

#endif

}  // namespace adit::server
