#pragma once
// The API routes the web viewer needs beyond localize (all documented in /openapi.json):
//   GET  /v1/maps/{map}/cloud?max_points=N   the map's points, decimated, as
//                                           application/x-adit-cloud (map_cloud.hpp)
//   GET  /v1/maps/{map}/provenance           the package's provenance and its ground
//                                           control residuals as a flat table
//   POST /v1/decode?format=F&max_points=N    an uploaded scan (any format localize takes)
//                                           back as application/x-adit-cloud, in its own
//                                           frame, so the page can draw it at a pose
// Decoding reads the whole upload, so it runs as a compute-pool job like localize.

#include <functional>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "http_types.hpp"
#include "map_cloud.hpp"
#include "map_registry.hpp"
#include "query.hpp"

namespace adit::server {

/// max_points from a query (absent: limits.default_points); throws HttpError 400 for
/// unknown parameters or a value outside 1..limits.max_points.
std::size_t parse_cloud_query(const std::vector<std::pair<std::string, std::string>>& query,
                              const CloudLimits& limits, std::optional<io::Format>* format);

/// GET /v1/maps/{map}/cloud; throws HttpError 404 when the map has no points to show.
Response map_cloud_response(const MapEntry& map, const Target& target, const CloudLimits& limits,
                            unsigned version, bool keep_alive);

/// GET /v1/maps/{map}/provenance: {map, map_version, crs, origin, provenance,
/// control_points: [{id, role, dE, dN, dH, d3d, loo_d3d}], georef_rms} (control_points
/// empty and georef_rms null when the package records no georeferencing).
nlohmann::json provenance_json(const MapEntry& map);

/// POST /v1/decode as a job: the scan in `request`'s body (octet-stream) as a binary
/// cloud. Throws HttpError (400, 415) for what can be told before decoding.
std::function<Response()> decode_job(Request&& request, const Target& target,
                                     const CloudLimits& limits);

}  // namespace adit::server
