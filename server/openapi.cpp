#include "openapi.hpp"

namespace adit::server {
namespace {

// Kept as JSON text so that it reads like the document it is.
constexpr const char* kDocument = R"json({
  "openapi": "3.0.3",
  "info": {
    "title": "adit-server",
    "version": "0.1.0",
    "description": "Global relocalization of LiDAR scans in georeferenced underground mine maps. Poses are given in the map frame (grid east, grid north, up; metres from the map package's origin) and in the map's CRS. Errors are RFC 9457 problem+json. When the server has a token, every route but /healthz needs 'Authorization: Bearer <token>'."
  },
  "paths": {
    "/v1/maps/{map}/localize": {
      "post": {
        "summary": "Localize a scan against a map",
        "description": "The body is the scan file (LAS 1.2-1.4, PLY, PCD, XYZ text; format detected from its bytes unless 'format' is given) as application/octet-stream, or multipart/form-data with parts 'scan' (the file), optional 'trajectory' (TUM text, T_scan_sensor poses) and optional 'options' (a JSON object with the query parameters' names). Each response names the map and its version.",
        "parameters": [
          {"$ref": "#/components/parameters/map"},
          {"name": "format", "in": "query", "schema": {"type": "string", "enum": ["las", "laz", "pcd", "ply", "xyz", "csv", "txt", "pts", "e57"]}, "description": "Overrides format detection. LAZ and E57 are refused with 415."},
          {"name": "gravity_aligned", "in": "query", "schema": {"type": "boolean"}, "description": "The scan's z axis is up (levelled by an IMU to about 0.2 deg): search x, y, z and yaw only; ICP holds the tilt to that."},
          {"name": "prior", "in": "query", "schema": {"type": "string", "pattern": "^[^,]+,[^,]+,[^,]+,[^,]+$"}, "description": "E,N,H,R: grid easting, northing, height and a search radius, metres."},
          {"name": "zone", "in": "query", "schema": {"type": "string"}, "description": "Restrict the search to a named zone of the map package."},
          {"name": "max_hypotheses", "in": "query", "schema": {"type": "integer", "minimum": 1, "maximum": 100}, "description": "Distinct candidates returned (default 5)."},
          {"name": "timeout_ms", "in": "query", "schema": {"type": "integer", "minimum": 1, "maximum": 600000}, "description": "Localization budget in milliseconds (default 30000); past it, reason 'timeout'."},
          {"name": "seed", "in": "query", "schema": {"type": "integer", "minimum": 0}, "description": "Random seed (default 1); the same request and seed give the same result."},
          {"name": "tolerance_m", "in": "query", "schema": {"type": "number", "exclusiveMinimum": true, "minimum": 0}, "description": "1-sigma accepted along a degenerate direction, metres (default 0.3)."},
          {"name": "tolerance_deg", "in": "query", "schema": {"type": "number", "exclusiveMinimum": true, "minimum": 0}, "description": "1-sigma accepted about a degenerate axis, degrees (default 1)."}
        ],
        "requestBody": {
          "required": true,
          "content": {
            "application/octet-stream": {"schema": {"type": "string", "format": "binary"}},
            "multipart/form-data": {
              "schema": {
                "type": "object",
                "required": ["scan"],
                "properties": {
                  "scan": {"type": "string", "format": "binary"},
                  "trajectory": {"type": "string", "description": "TUM text: t x y z qx qy qz qw"},
                  "options": {"$ref": "#/components/schemas/LocalizeOptions"}
                }
              }
            }
          }
        },
        "responses": {
          "200": {"description": "The verdict: localized, or not with a reason and the evidence.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/LocalizationResult"}}}},
          "400": {"$ref": "#/components/responses/Problem"},
          "401": {"$ref": "#/components/responses/Problem"},
          "404": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"},
          "413": {"$ref": "#/components/responses/Problem"},
          "415": {"$ref": "#/components/responses/Problem"},
          "422": {"$ref": "#/components/responses/Problem"},
          "500": {"$ref": "#/components/responses/Problem"},
          "503": {"$ref": "#/components/responses/Busy"}
        }
      }
    },
    "/v1/maps": {
      "get": {
        "summary": "The maps this server localizes against",
        "responses": {
          "200": {"description": "Every loaded map.", "content": {"application/json": {"schema": {"type": "object", "required": ["maps"], "properties": {"maps": {"type": "array", "items": {"$ref": "#/components/schemas/MapInfo"}}}}}}},
          "401": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/v1/maps/{map}": {
      "get": {
        "summary": "One map: CRS, origin, bounds, point counts, build parameters",
        "parameters": [{"$ref": "#/components/parameters/map"}],
        "responses": {
          "200": {"description": "The map.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/MapInfo"}}}},
          "401": {"$ref": "#/components/responses/Problem"},
          "404": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/v1/maps/{map}/cloud": {
      "get": {
        "summary": "The map's points for the web viewer, decimated, as binary",
        "description": "application/x-adit-cloud, little-endian: 8 bytes magic 'ADITPTS1', uint32 count, uint32 total (points before decimation), float64 origin[3] (grid E, N, H of the map frame's 0,0,0), then count x float32 xyz offsets from the origin (map frame: grid east, north, up; metres). Points are evenly spaced picks of the package's points.",
        "parameters": [
          {"$ref": "#/components/parameters/map"},
          {"$ref": "#/components/parameters/max_points"}
        ],
        "responses": {
          "200": {"$ref": "#/components/responses/Cloud"},
          "400": {"$ref": "#/components/responses/Problem"},
          "401": {"$ref": "#/components/responses/Problem"},
          "404": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/v1/maps/{map}/provenance": {
      "get": {
        "summary": "The map package's provenance and ground control residuals",
        "parameters": [{"$ref": "#/components/parameters/map"}],
        "responses": {
          "200": {"description": "What the package was built from; control_points is empty when it records no georeferencing.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Provenance"}}}},
          "401": {"$ref": "#/components/responses/Problem"},
          "404": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/v1/decode": {
      "post": {
        "summary": "Decode a scan file into the viewer's binary cloud",
        "description": "The body is a scan file as localize takes it (application/octet-stream; LAS, PLY, PCD, XYZ). The answer is application/x-adit-cloud (see /v1/maps/{map}/cloud) in the scan's own frame: origin and offsets as the file holds them, so a page can draw the scan at a returned T_map_scan.",
        "parameters": [
          {"name": "format", "in": "query", "schema": {"type": "string", "enum": ["las", "laz", "pcd", "ply", "xyz", "csv", "txt", "pts", "e57"]}, "description": "Overrides format detection."},
          {"$ref": "#/components/parameters/max_points"}
        ],
        "requestBody": {"required": true, "content": {"application/octet-stream": {"schema": {"type": "string", "format": "binary"}}}},
        "responses": {
          "200": {"$ref": "#/components/responses/Cloud"},
          "400": {"$ref": "#/components/responses/Problem"},
          "401": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"},
          "413": {"$ref": "#/components/responses/Problem"},
          "415": {"$ref": "#/components/responses/Problem"},
          "422": {"$ref": "#/components/responses/Problem"},
          "500": {"$ref": "#/components/responses/Problem"},
          "503": {"$ref": "#/components/responses/Busy"}
        }
      }
    },
    "/": {
      "get": {
        "summary": "The web viewer (no token needed: it holds no map data)",
        "responses": {
          "200": {"description": "The viewer page.", "content": {"text/html": {"schema": {"type": "string"}}}},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/ui/{file}": {
      "get": {
        "summary": "The web viewer's own files (compiled into the server; no token needed)",
        "parameters": [{"name": "file", "in": "path", "required": true, "schema": {"type": "string"}, "description": "e.g. viewer.js, viewer.css, provenance.html"}],
        "responses": {
          "200": {"description": "The file.", "content": {"text/html": {"schema": {"type": "string"}}, "text/javascript": {"schema": {"type": "string"}}, "text/css": {"schema": {"type": "string"}}}},
          "404": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/vendor/three/{path}": {
      "get": {
        "summary": "three.js files for the viewer, from the server's --three-root (Debian libjs-three); no token needed",
        "parameters": [{"name": "path", "in": "path", "required": true, "schema": {"type": "string"}, "description": "A .js file below the three.js root, e.g. build/three.module.js (may contain '/'; never '..')."}],
        "responses": {
          "200": {"description": "The file.", "content": {"text/javascript": {"schema": {"type": "string"}}}},
          "404": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/healthz": {
      "get": {
        "summary": "Liveness: the process answers (no token needed)",
        "responses": {
          "200": {"description": "Alive.", "content": {"application/json": {"schema": {"type": "object", "required": ["status"], "properties": {"status": {"type": "string", "enum": ["ok"]}}}}}},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/readyz": {
      "get": {
        "summary": "Readiness: at least one map is loaded",
        "responses": {
          "200": {"description": "Ready.", "content": {"application/json": {"schema": {"type": "object", "required": ["status", "maps"], "properties": {"status": {"type": "string", "enum": ["ready"]}, "maps": {"type": "array", "items": {"type": "string"}}}}}}},
          "401": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"},
          "503": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/metrics": {
      "get": {
        "summary": "Prometheus metrics (text format 0.0.4)",
        "responses": {
          "200": {"description": "Requests by status, latency histograms per stage, requests in flight, compute queue length.", "content": {"text/plain": {"schema": {"type": "string"}}}},
          "401": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    },
    "/openapi.json": {
      "get": {
        "summary": "This document",
        "responses": {
          "200": {"description": "OpenAPI 3.0 document.", "content": {"application/json": {"schema": {"type": "object", "required": ["openapi", "paths"]}}}},
          "401": {"$ref": "#/components/responses/Problem"},
          "405": {"$ref": "#/components/responses/Problem"}
        }
      }
    }
  },
  "components": {
    "parameters": {
      "map": {"name": "map", "in": "path", "required": true, "schema": {"type": "string"}, "description": "A map name given to adit-server --map NAME=FILE."},
      "max_points": {"name": "max_points", "in": "query", "schema": {"type": "integer", "minimum": 1, "maximum": 2000000}, "description": "At most this many points are sent (default 300000), evenly spaced over the cloud."}
    },
    "responses": {
      "Problem": {"description": "RFC 9457 problem details.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
      "Cloud": {"description": "Points as application/x-adit-cloud (40-byte header with the float64 origin, then float32 xyz offsets).", "content": {"application/x-adit-cloud": {"schema": {"type": "string", "format": "binary"}}}},
      "Busy": {"description": "The compute queue is full; retry after the Retry-After seconds.", "headers": {"Retry-After": {"schema": {"type": "integer"}}}, "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}}
    },
    "schemas": {
      "Problem": {
        "type": "object",
        "required": ["type", "title", "status", "detail"],
        "properties": {
          "type": {"type": "string"},
          "title": {"type": "string"},
          "status": {"type": "integer"},
          "detail": {"type": "string"},
          "instance": {"type": "string"},
          "map": {"type": "string"},
          "map_version": {"type": "string"}
        }
      },
      "LocalizeOptions": {
        "type": "object",
        "additionalProperties": false,
        "properties": {
          "format": {"type": "string"},
          "gravity_aligned": {"type": "boolean"},
          "prior": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4, "description": "[E, N, H, R], metres; the string \"E,N,H,R\" is accepted too."},
          "zone": {"type": "string"},
          "max_hypotheses": {"type": "integer", "minimum": 1, "maximum": 100},
          "timeout_ms": {"type": "integer", "minimum": 1, "maximum": 600000},
          "seed": {"type": "integer", "minimum": 0},
          "tolerance_m": {"type": "number"},
          "tolerance_deg": {"type": "number"}
        }
      },
      "MapInfo": {
        "type": "object",
        "required": ["name", "version"],
        "properties": {
          "name": {"type": "string"},
          "version": {"type": "string", "description": "The package checksum."},
          "crs": {"type": "object"},
          "origin": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
          "bounds": {"type": "object"},
          "counts": {"type": "object"},
          "parameters": {"type": "object"}
        }
      },
      "Provenance": {
        "type": "object",
        "required": ["map", "map_version", "provenance", "control_points", "georef_rms"],
        "properties": {
          "map": {"type": "string"},
          "map_version": {"type": "string"},
          "crs": {"type": "object", "nullable": true},
          "origin": {"type": "array", "items": {"type": "number"}, "nullable": true},
          "provenance": {"type": "object", "description": "As stored in the package: tool, created_utc, inputs, georef (the adit-map georef report) when packed with --georef-report."},
          "control_points": {
            "type": "array",
            "items": {
              "type": "object",
              "required": ["id", "role", "dE", "dN", "dH", "d3d", "loo_d3d"],
              "properties": {
                "id": {"type": "string"},
                "role": {"type": "string", "description": "control, check or outlier"},
                "dE": {"type": "number", "nullable": true},
                "dN": {"type": "number", "nullable": true},
                "dH": {"type": "number", "nullable": true},
                "d3d": {"type": "number", "nullable": true},
                "loo_d3d": {"type": "number", "nullable": true, "description": "Leave-one-out 3-D residual; null where the rest cannot be fitted."}
              }
            },
            "description": "Grid residuals of the georeferencing fit, metres."
          },
          "georef_rms": {"type": "object", "nullable": true, "description": "fit_3d, fit_horizontal, fit_vertical, leave_one_out_3d, check_3d (metres)."}
        }
      },
      "Vector3": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
      "PoseMap": {
        "type": "object",
        "required": ["position", "quaternion_xyzw", "matrix"],
        "properties": {
          "position": {"$ref": "#/components/schemas/Vector3"},
          "quaternion_xyzw": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4},
          "matrix": {"type": "array", "minItems": 4, "maxItems": 4, "items": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4}, "description": "4x4 row-major T_map_scan."}
        }
      },
      "PoseCrs": {
        "type": "object",
        "required": ["crs", "easting", "northing", "height", "latitude", "longitude", "heading_grid_deg", "heading_true_deg", "convergence_deg", "height_datum"],
        "properties": {
          "crs": {"type": "string"},
          "easting": {"type": "number"},
          "northing": {"type": "number"},
          "height": {"type": "number"},
          "latitude": {"type": "number"},
          "longitude": {"type": "number"},
          "heading_grid_deg": {"type": "number", "description": "Clockwise from grid north."},
          "heading_true_deg": {"type": "number", "description": "Grid heading + convergence."},
          "convergence_deg": {"type": "number"},
          "height_datum": {"type": "string"}
        }
      },
      "TimedPose": {
        "type": "object",
        "required": ["t", "pose_map", "pose_crs"],
        "properties": {
          "t": {"type": "number"},
          "pose_map": {"$ref": "#/components/schemas/PoseMap"},
          "pose_crs": {"$ref": "#/components/schemas/PoseCrs"}
        }
      },
      "Hypothesis": {
        "type": "object",
        "required": ["rank", "pose_map", "score", "fitness", "inlier_rmse_m", "inliers", "free_space_violation"],
        "properties": {
          "rank": {"type": "integer", "minimum": 1},
          "pose_map": {"$ref": "#/components/schemas/PoseMap"},
          "score": {"type": "number"},
          "fitness": {"type": "number"},
          "inlier_rmse_m": {"type": "number"},
          "inliers": {"type": "integer"},
          "free_space_violation": {"type": "number"}
        }
      },
      "LocalizationResult": {
        "type": "object",
        "required": ["map", "map_version", "localized", "reason", "detail", "pose_map", "pose_crs", "quality", "hypotheses", "ambiguity_ratio", "timing_ms"],
        "properties": {
          "map": {"type": "string"},
          "map_version": {"type": "string"},
          "localized": {"type": "boolean"},
          "reason": {"type": "string", "nullable": true, "enum": ["ambiguous", "degenerate", "no_overlap", "too_few_points", "timeout", null], "description": "null when localized."},
          "detail": {"type": "string"},
          "pose_map": {"$ref": "#/components/schemas/PoseMap"},
          "pose_crs": {"$ref": "#/components/schemas/PoseCrs"},
          "quality": {
            "type": "object",
            "required": ["measured", "inlier_rmse_m", "fitness", "inliers", "covariance", "degenerate_directions"],
            "properties": {
              "measured": {
                "type": "object",
                "description": "What was measured of scan and map, and the verification band derived from it: band_m = 3 x fit_sigma_m, or 3 x the best fit's own residual sigma when wider (band_seen_m), at least 0.10 m and at most 0.4 of the map's cell (0.2 m for 0.5 m cells).",
                "required": ["scan_spacing_m", "scan_noise_m", "map_noise_m", "scan_residual_m", "map_residual_m", "fit_sigma_m", "band_m", "band_seen_m"],
                "properties": {
                  "scan_spacing_m": {"type": "number", "description": "Median nearest-neighbour distance of the scan's fine cloud."},
                  "scan_noise_m": {"type": "number", "description": "Robust sigma of the scan's points about local planes."},
                  "map_noise_m": {"type": "number", "description": "The same of the map, recorded at pack time."},
                  "scan_residual_m": {"type": "number", "description": "Robust sigma of the scan's fine points against the planes of its own 0.5 m cloud, as verification measures scan against map."},
                  "map_residual_m": {"type": "number", "description": "The same of the map, recorded at pack time."},
                  "fit_sigma_m": {"type": "number", "description": "sqrt((scan_residual^2 + map_residual^2) / 2): a true fit's residual scale."},
                  "band_m": {"type": "number", "description": "Point-to-plane distance within which a scan point supports a pose."},
                  "band_seen_m": {"type": "number", "description": "3 x the robust sigma of the first best fit's residuals; when wider than the predicted band, the band widened to it (up to the cap) and every candidate was scored again."}
                }
              },
              "inlier_rmse_m": {"type": "number"},
              "fitness": {"type": "number"},
              "inliers": {"type": "integer"},
              "covariance": {"type": "array", "minItems": 6, "maxItems": 6, "items": {"type": "array", "minItems": 6, "maxItems": 6, "items": {"type": "number", "nullable": true}}, "description": "6x6, x y z roll pitch yaw, map frame, m2 and rad2; null where unbounded."},
              "degenerate_directions": {"type": "array", "items": {"type": "string"}}
            }
          },
          "hypotheses": {"type": "array", "items": {"$ref": "#/components/schemas/Hypothesis"}},
          "ambiguity_ratio": {"type": "number", "description": "Score of the next distinct pose that fits as tightly as a match must (inlier RMSE within 0.42 of the verification band, quality.measured.band_m) over the best's; 0 when there is none. At 0.85 or more the answer is ambiguous (0.5 when the best fit has a weak direction, 0.6 when only the drift search found it)."},
          "trajectory_crs": {"type": "array", "maxItems": 2000, "items": {"$ref": "#/components/schemas/TimedPose"}, "description": "Present when a trajectory was sent: its poses in the grid (empty when not localized); of a trajectory longer than 2000 poses every trajectory_stride-th and the last."},
          "trajectory_poses": {"type": "integer", "description": "Present when a trajectory was sent: how many poses it had."},
          "trajectory_stride": {"type": "integer", "minimum": 1, "description": "Present when a trajectory was sent: trajectory_crs holds every this-th pose (and the last)."},
          "pose_latest_crs": {"allOf": [{"$ref": "#/components/schemas/TimedPose"}], "nullable": true, "description": "Present when a trajectory was sent."},
          "timing_ms": {"type": "object", "required": ["total"], "additionalProperties": {"type": "number"}}
        }
      }
    }
  }
})json";

}  // namespace

const nlohmann::json& openapi_document() {
  static const nlohmann::json doc = nlohmann::json::parse(kDocument);
  return doc;
}

}  // namespace adit::server
