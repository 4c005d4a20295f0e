#pragma once
// The request handler: routing, parsing and serialization, request -> response, with
// no sockets. Localization is the one expensive step; route() returns it as a job for
// the compute pool instead of running it, so I/O threads never localize.
//
// Routes: POST /v1/maps/{map}/localize, GET /v1/maps, GET /v1/maps/{map}, GET /healthz,
// GET /readyz, GET /metrics, GET /openapi.json; for the web viewer GET /, /ui/{file},
// /vendor/three/{path} (viewer_assets.hpp), GET /v1/maps/{map}/cloud,
// GET /v1/maps/{map}/provenance, POST /v1/decode (viewer_routes.hpp). Errors are
// problem+json (problem.hpp).

#include <functional>
#include <optional>
#include <string>

#include "http_types.hpp"
#include "map_cloud.hpp"
#include "map_registry.hpp"
#include "metrics.hpp"
#include "query.hpp"
#include "viewer_assets.hpp"

namespace adit::server {

struct HandlerConfig {
  std::string token;      ///< bearer token; empty: no authentication
  int retry_after_s = 2;  ///< Retry-After of a 503
  ViewerConfig viewer;    ///< where the web viewer finds three.js
  CloudLimits cloud;      ///< decimation limits of the viewer's cloud routes
};

/// Whether the compute pool would take a job now, and how many may wait in it.
struct ComputeRoom {
  bool available = true;
  std::size_t capacity = 0;
};

/// Either a response now, or a job producing it (run on the compute pool).
struct Routed {
  std::optional<Response> response;
  std::function<Response()> job;
  const MapEntry* map = nullptr;  ///< the map the job is for
  std::string target;
  unsigned version = 11;
  bool keep_alive = true;
};

class Handler {
 public:
  Handler(const MapRegistry& maps, Metrics& metrics, HandlerConfig config);

  /// An answer from the header alone, before any body is read, or nullopt to go on reading:
  /// 400 for a body that cannot be delimited, 401 without a valid token, and for an upload
  /// to localize 404 (no such map), 415 (content type) or 503 (no room in the compute queue).
  std::optional<Response> check_header(const RequestHeader& header,
                                       const ComputeRoom& room = {}) const;

  /// Routes a complete request; cheap (no decoding of the scan).
  Routed route(Request&& request) const;

  /// The 503 for a job the compute pool had no room for.
  Response busy(const Routed& routed, std::size_t queue_capacity) const;

  /// route() and, if it made a job, runs it here (tests, and tools without a pool).
  Response handle(Request&& request) const;

 private:
  void route_service(Request&& request, const Target& target, Routed& out) const;
  const MapEntry& named_map(const std::string& path) const;
  Routed route_map(Request&& request, const MapEntry& map, const Target& target, Routed& out) const;
  Routed localize(Request&& request, const MapEntry& map, const Target& target) const;
  bool authorized(const RequestHeader& header) const;
  std::optional<Response> check_access(const RequestHeader& header) const;  // framing, token
  std::optional<Response> admit_upload(const RequestHeader& header, const ComputeRoom& room) const;

  const MapRegistry& maps_;
  Metrics& metrics_;
  HandlerConfig config_;
  ViewerAssets viewer_;
};

}  // namespace adit::server
