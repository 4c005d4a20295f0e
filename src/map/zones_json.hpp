#pragma once
// Zones in the package's JSON header: {"name", "zmin", "zmax" (null = unbounded),
// "outline": [[E, N], ...], "holes": [[[E, N], ...], ...]}.

#include <nlohmann/json.hpp>
#include <vector>

#include "adit/map/zones.hpp"

namespace adit::map::detail {

nlohmann::json zones_to_json(const std::vector<Zone>& zones);
/// Throws ZoneError on malformed entries.
std::vector<Zone> zones_from_json(const nlohmann::json& j);

}  // namespace adit::map::detail
