#include "viewer_routes.hpp"

#include <charconv>
#include <memory>

#include "adit/io/read.hpp"
#include "problem.hpp"

namespace adit::server {
namespace {

using nlohmann::json;

Response binary_response(std::string body, unsigned version, bool keep_alive) {
  Response res{http::status::ok, version};
  res.set(http::field::server, kServerName);
  res.set(http::field::content_type, kCloudMediaType);
  res.set(http::field::cache_control, "no-cache");
  res.keep_alive(keep_alive);
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

json number_or_null(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return nullptr;
  return j[key];
}

}  // namespace

std::size_t parse_cloud_query(const std::vector<std::pair<std::string, std::string>>& query,
                              const CloudLimits& limits, std::optional<io::Format>* format) {
  std::size_t max_points = limits.default_points;
  for (const auto& [key, value] : query) {
    if (key == "max_points") {
      std::size_t v = 0;
      const auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || ec != std::errc() || p != value.data() + value.size() || v < 1 ||
          v > limits.max_points) {
        throw HttpError(http::status::bad_request, "max_points='" + value +
                                                       "': expected an integer from 1 to " +
                                                       std::to_string(limits.max_points));
      }
      max_points = v;
    } else if (key == "format" && format != nullptr) {
      *format = io::parse_format(value);
      if (!*format) {
        throw HttpError(http::status::bad_request,
                        "format='" + value + "': expected las, pcd, ply or xyz");
      }
    } else {
      throw HttpError(http::status::bad_request, "unknown query parameter '" + key +
                                                     "'; expected max_points" +
                                                     (format != nullptr ? ", format" : ""));
    }
  }
  return max_points;
}

Response map_cloud_response(const MapEntry& map, const Target& target, const CloudLimits& limits,
                            unsigned version, bool keep_alive) {
  const std::size_t max_points = parse_cloud_query(target.query, limits, nullptr);
  if (map.cloud.points.empty()) {
    throw HttpError(http::status::not_found, "map '" + map.name + "' has no points to show");
  }
  return binary_response(encode_cloud(map.cloud.origin, map.cloud.points, max_points), version,
                         keep_alive);
}

json provenance_json(const MapEntry& map) {
  const json& info = map.info;
  json out{{"map", map.name}, {"map_version", map.version}};
  out["crs"] = info.contains("crs") ? info["crs"] : json(nullptr);
  out["origin"] = info.contains("origin") ? info["origin"] : json(nullptr);
  out["provenance"] = info.contains("provenance") && info["provenance"].is_object()
                          ? info["provenance"]
                          : json::object();
  json table = json::array();
  json rms = nullptr;
  const json& prov = out["provenance"];
  if (prov.contains("georef") && prov["georef"].is_object()) {
    const json& g = prov["georef"];
    if (g.contains("rms") && g["rms"].is_object()) rms = g["rms"];
    if (g.contains("points") && g["points"].is_array()) {
      for (const auto& p : g["points"]) {
        if (!p.is_object()) continue;
        const json r = p.contains("residual") ? p["residual"] : json::object();
        table.push_back(
            {{"id", p.contains("id") && p["id"].is_string() ? p["id"] : json("")},
             {"role", p.contains("role") && p["role"].is_string() ? p["role"] : json("control")},
             {"dE", number_or_null(r, "dE")},
             {"dN", number_or_null(r, "dN")},
             {"dH", number_or_null(r, "dH")},
             {"d3d", number_or_null(r, "d3d")},
             {"loo_d3d",
              number_or_null(p.contains("leave_one_out") ? p["leave_one_out"] : json(nullptr),
                             "d3d")}});
      }
    }
  }
  out["control_points"] = std::move(table);
  out["georef_rms"] = std::move(rms);
  return out;
}

std::function<Response()> decode_job(Request&& request, const Target& target,
                                     const CloudLimits& limits) {
  std::optional<io::Format> format;
  const std::size_t max_points = parse_cloud_query(target.query, limits, &format);
  std::string type(request[http::field::content_type]);
  type = type.substr(0, type.find(';'));
  while (!type.empty() && type.back() == ' ') type.pop_back();
  if (!type.empty() && type != "application/octet-stream") {
    throw HttpError(http::status::unsupported_media_type,
                    "Content-Type '" + type +
                        "' is not accepted: send the scan file as "
                        "application/octet-stream");
  }
  if (request.body().empty()) {
    throw HttpError(http::status::bad_request,
                    "the request body is empty: send the scan file (LAS, PLY, PCD or XYZ)");
  }
  auto req = std::make_shared<Request>(std::move(request));
  const std::string path = target.path;
  return [req, format, max_points, path] {
    const unsigned version = req->version();
    const bool keep_alive = req->keep_alive();
    try {
      const auto& body = req->body();
      io::ReadResult read;
      try {
        read = io::read_cloud(std::as_bytes(std::span(body.data(), body.size())), "scan", format);
      } catch (const io::UnsupportedFormat& e) {
        throw HttpError(http::status::unsupported_media_type, e.what());
      } catch (const io::ReadError& e) {
        throw HttpError(http::status::unsupported_media_type,
                        std::string(e.what()) + " (send LAS 1.2-1.4, PLY, PCD or XYZ text)");
      }
      if (read.cloud.empty()) {
        throw HttpError(http::status::unprocessable_entity, "the scan has no points");
      }
      return binary_response(encode_cloud(read.cloud.origin, read.cloud.points, max_points),
                             version, keep_alive);
    } catch (const HttpError& e) {
      return problem_response(e.status(), e.what(), path, version, keep_alive);
    } catch (const std::exception& e) {
      return problem_response(http::status::internal_server_error,
                              std::string("decoding failed: ") + e.what(), path, version,
                              keep_alive);
    }
  };
}

}  // namespace adit::server
