#include "handler.hpp"

#include <chrono>
#include <memory>

#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"
#include "adit/ms_since.hpp"
#include "multipart.hpp"
#include "openapi.hpp"
#include "problem.hpp"
#include "result_json.hpp"
#include "viewer_routes.hpp"

namespace adit::server {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace beast = boost::beast;

json map_extra(const MapEntry* map) {
  if (map == nullptr) return nullptr;
  return json{{"map", map->name}, {"map_version", map->version}};
}

void name_map(Response& res, const MapEntry* map) {
  if (map == nullptr) return;
  res.set("X-Adit-Map", map->name);
  res.set("X-Adit-Map-Version", map->version);
}

Response problem(const HttpError& e, const std::string& target, unsigned version, bool keep_alive,
                 const MapEntry* map) {
  json extra = e.extra().is_object() ? e.extra() : json::object();
  if (map != nullptr) extra.update(map_extra(map));
  Response res = problem_response(e.status(), e.what(), target, version, keep_alive, extra);
  name_map(res, map);
  return res;
}

json map_summary(const MapEntry& m) {
  json j = m.info.is_object() ? m.info : json::object();
  j["name"] = m.name;
  j["version"] = m.version;
  return j;
}

bool constant_time_equal(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

// The parts of a localize request once its body is split.
struct Upload {
  std::string_view scan;
  std::string scan_name = "scan";
  std::string_view trajectory;
  bool has_trajectory = false;
};

Upload split_multipart(std::string_view body, const std::string& boundary, LocalizeRequest& lr) {
  std::vector<MultipartPart> parts;
  try {
    parts = parse_multipart(body, boundary);
  } catch (const MultipartError& e) {
    throw HttpError(http::status::bad_request, e.what());
  }
  Upload up;
  bool have_scan = false, have_options = false;
  for (const auto& p : parts) {
    if (p.name == "scan") {
      if (have_scan) throw HttpError(http::status::bad_request, "multipart: two 'scan' parts");
      have_scan = true;
      up.scan = p.data;
      if (!p.filename.empty()) up.scan_name = p.filename;
    } else if (p.name == "trajectory") {
      if (up.has_trajectory) {
        throw HttpError(http::status::bad_request, "multipart: two 'trajectory' parts");
      }
      up.has_trajectory = true;
      up.trajectory = p.data;
    } else if (p.name == "options") {
      if (have_options)
        throw HttpError(http::status::bad_request, "multipart: two 'options' parts");
      have_options = true;
      apply_options_json(p.data, lr);
    } else {
      throw HttpError(http::status::bad_request, "multipart: unknown part '" + p.name +
                                                     "'; expected scan, trajectory, options");
    }
  }
  if (!have_scan) throw HttpError(http::status::bad_request, "multipart: no 'scan' part");
  return up;
}

}  // namespace

Handler::Handler(const MapRegistry& maps, Metrics& metrics, HandlerConfig config)
    : maps_(maps), metrics_(metrics), config_(std::move(config)), viewer_(config_.viewer) {}

bool Handler::authorized(const RequestHeader& header) const {
  if (config_.token.empty()) return true;
  const auto it = header.find(http::field::authorization);
  if (it == header.end()) return false;
  const std::string_view value = it->value();
  constexpr std::string_view scheme = "bearer ";  // auth schemes are case-insensitive
  if (value.size() < scheme.size() || !beast::iequals(value.substr(0, scheme.size()), scheme)) {
    return false;
  }
  return constant_time_equal(value.substr(scheme.size()), config_.token);
}

namespace {

// RFC 9112 §6.3 and §3.2: a body framed by anything but exactly `chunked` (or by both a length
// and an encoding), or an HTTP/1.1 request without Host, cannot be delimited safely: the rest
// of the connection could be read as another request. Answered 400 and closed.
std::optional<std::string> framing_problem(const RequestHeader& header) {
  const auto te = header.equal_range(http::field::transfer_encoding);
  const auto encodings = std::distance(te.first, te.second);
  if (encodings > 0) {
    std::string_view value = te.first->value();
    while (!value.empty() && (value.front() == ' ' || value.front() == '\t'))
      value.remove_prefix(1);
    while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.remove_suffix(1);
    if (encodings > 1 || !beast::iequals(value, "chunked"))
      return "Transfer-Encoding '" + std::string(te.first->value()) +
             "' is not accepted: send the body with Content-Length, or chunked alone";
    if (header.find(http::field::content_length) != header.end())
      return "both Content-Length and Transfer-Encoding are given: send one";
  }
  if (header.version() >= 11 && header.find(http::field::host) == header.end())
    return "an HTTP/1.1 request needs a Host header";
  return std::nullopt;
}

}  // namespace

std::optional<Response> Handler::check_header(const RequestHeader& header,
                                              const ComputeRoom& room) const {
  if (auto denied = check_access(header)) return denied;
  return admit_upload(header, room);
}

std::optional<Response> Handler::check_access(const RequestHeader& header) const {
  const std::string_view target = header.target();
  const std::string_view path = target.substr(0, target.find('?'));
  if (const auto problem = framing_problem(header))
    return problem_response(http::status::bad_request, *problem, std::string(path),
                            header.version(), false);
  // The viewer's static files hold no map data: public, so a browser can load the page
  // and then send the token with its API requests.
  if (path == "/healthz" || ViewerAssets::handles(path) || authorized(header)) return std::nullopt;
  Response res = problem_response(
      http::status::unauthorized,
      header.find(http::field::authorization) == header.end()
          ? "this server requires 'Authorization: Bearer <token>' on every route but /healthz"
          : "the bearer token is not valid for this server",
      std::string(path), header.version(), false);
  res.set(http::field::www_authenticate, "Bearer realm=\"adit\"");
  return res;
}

namespace {

// A route answers one method; any other is a 405 naming it.
void require_method(const Request& req, http::verb verb, const std::string& path) {
  if (req.method() == verb) return;
  throw HttpError(http::status::method_not_allowed,
                  std::string(req.method_string()) + " is not allowed on " + path + "; use " +
                      std::string(http::to_string(verb)),
                  json{{"allow", std::string(http::to_string(verb))}});
}

// /v1/maps/NAME/TAIL: NAME, and TAIL with its slash ("" for the map itself).
std::pair<std::string, std::string> map_path(const std::string& p) {
  const std::string rest = p.substr(9);
  const auto slash = rest.find('/');
  return {rest.substr(0, slash), slash == std::string::npos ? "" : rest.substr(slash)};
}

}  // namespace

Routed Handler::route(Request&& req) const {
  // HEAD is GET without the body (RFC 9110 §9.3.2): the same status and headers.
  if (req.method() == http::verb::head) {
    req.method(http::verb::get);
    Routed out = route(std::move(req));
    if (out.response) {
      const auto length = out.response->body().size();
      out.response->body().clear();
      out.response->content_length(length);
    }
    return out;
  }
  Routed out;
  out.version = req.version();
  out.keep_alive = req.keep_alive();
  out.target = std::string(req.target());
  const MapEntry* map = nullptr;
  try {
    if (auto denied = check_access(req)) {
      out.response = std::move(*denied);
      return out;
    }
    const Target target = parse_target(req.target());
    out.target = target.path;
    const std::string& p = target.path;
    if (p.rfind("/v1/maps/", 0) == 0 && p != "/v1/maps/") {
      map = &named_map(p);
      return route_map(std::move(req), *map, target, out);
    }
    route_service(std::move(req), target, out);
  } catch (const HttpError& e) {
    out.response = problem(e, out.target, out.version, out.keep_alive, map);
    if (e.status() == http::status::method_not_allowed && e.extra().contains("allow")) {
      out.response->set(http::field::allow, e.extra()["allow"].get<std::string>());
    }
  }
  return out;
}

// The routes that name no map: health, readiness, metrics, the API document, the viewer,
// decoding an upload and the list of maps.
void Handler::route_service(Request&& req, const Target& target, Routed& out) const {
  const std::string& p = target.path;
  const auto ok = [&](const json& body) {
    return json_response(http::status::ok, body, out.version, out.keep_alive);
  };
  if (p == "/healthz") {
    require_method(req, http::verb::get, p);
    out.response = ok(json{{"status", "ok"}});
  } else if (p == "/readyz") {
    require_method(req, http::verb::get, p);
    if (maps_.size() == 0) {
      throw HttpError(http::status::service_unavailable, "no map is loaded");
    }
    json names = json::array();
    for (const auto* m : maps_.all()) names.push_back(m->name);
    out.response = ok(json{{"status", "ready"}, {"maps", names}});
  } else if (p == "/metrics") {
    require_method(req, http::verb::get, p);
    Response res{http::status::ok, out.version};
    res.set(http::field::server, kServerName);
    res.set(http::field::content_type, "text/plain; version=0.0.4; charset=utf-8");
    res.keep_alive(out.keep_alive);
    res.body() = metrics_.render();
    res.prepare_payload();
    out.response = std::move(res);
  } else if (p == "/openapi.json") {
    require_method(req, http::verb::get, p);
    out.response = ok(openapi_document());
  } else if (ViewerAssets::handles(p)) {
    require_method(req, http::verb::get, p);
    out.response = viewer_.serve(p, out.version, out.keep_alive);
  } else if (p == "/v1/decode") {
    require_method(req, http::verb::post, p);
    out.job = decode_job(std::move(req), target, config_.cloud);
  } else if (p == "/v1/maps" || p == "/v1/maps/") {
    require_method(req, http::verb::get, p);
    json list = json::array();
    for (const auto* m : maps_.all()) list.push_back(map_summary(*m));
    out.response = ok(json{{"maps", list}});
  } else {
    throw HttpError(http::status::not_found, "no route " + p + "; see /openapi.json");
  }
}

// The map a /v1/maps/NAME[/...] path names; 404 for a route under it that does not exist or
// a name that is not loaded.
const MapEntry& Handler::named_map(const std::string& p) const {
  const auto [name, tail] = map_path(p);
  if (tail != "" && tail != "/localize" && tail != "/cloud" && tail != "/provenance") {
    throw HttpError(http::status::not_found, "no route " + p);
  }
  const MapEntry* map = maps_.find(name);
  if (map == nullptr) {
    std::string known;
    for (const auto* m : maps_.all()) known += (known.empty() ? "" : ", ") + m->name;
    throw HttpError(http::status::not_found,
                    "no map named '" + name + "' (maps: " + (known.empty() ? "none" : known) + ")");
  }
  return *map;
}

// /v1/maps/NAME: its summary, its cloud, its provenance, or a localization against it.
Routed Handler::route_map(Request&& req, const MapEntry& map, const Target& target,
                          Routed& out) const {
  const std::string& p = target.path;
  const std::string tail = map_path(p).second;
  if (tail == "/localize") {
    require_method(req, http::verb::post, p);
    return localize(std::move(req), map, target);
  }
  require_method(req, http::verb::get, p);
  if (tail.empty())
    out.response = json_response(http::status::ok, map_summary(map), out.version, out.keep_alive);
  else if (tail == "/cloud")
    out.response = map_cloud_response(map, target, config_.cloud, out.version, out.keep_alive);
  else
    out.response =
        json_response(http::status::ok, provenance_json(map), out.version, out.keep_alive);
  name_map(*out.response, &map);
  return std::move(out);
}

namespace {

// The multipart boundary of a localize request ("" for a bare scan file); 415 for any other
// content type.
std::string upload_boundary(const std::string& content_type) {
  std::string base = content_type.substr(0, content_type.find(';'));
  for (auto& c : base) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  while (!base.empty() && base.back() == ' ') base.pop_back();
  if (base == "multipart/form-data") {
    try {
      return multipart_boundary(content_type);
    } catch (const MultipartError& e) {
      throw HttpError(http::status::bad_request, e.what());
    }
  }
  if (!base.empty() && base != "application/octet-stream") {
    throw HttpError(http::status::unsupported_media_type,
                    "Content-Type '" + content_type +
                        "' is not accepted: send the scan file as application/octet-stream, or "
                        "multipart/form-data with parts scan, trajectory, options");
  }
  return "";
}

io::ReadResult decode_scan(const Upload& up, const std::optional<io::Format>& format) {
  try {
    return io::read_cloud(std::as_bytes(std::span(up.scan.data(), up.scan.size())), up.scan_name,
                          format);
  } catch (const io::UnsupportedFormat& e) {
    throw HttpError(http::status::unsupported_media_type, e.what());
  } catch (const io::ReadError& e) {
    throw HttpError(http::status::unsupported_media_type,
                    std::string(e.what()) + " (send LAS 1.2-1.4, PLY, PCD or XYZ text)");
  }
}

Trajectory decode_trajectory(const Upload& up) {
  if (!up.has_trajectory) return {};
  Trajectory trajectory;
  try {
    trajectory = io::parse_tum(up.trajectory, "trajectory");
  } catch (const io::ReadError& e) {
    throw HttpError(http::status::bad_request, e.what());
  }
  if (trajectory.empty()) {
    throw HttpError(http::status::bad_request, "trajectory: no poses in the TUM text");
  }
  return trajectory;
}

}  // namespace

Routed Handler::localize(Request&& req, const MapEntry& map, const Target& target) const {
  Routed out;
  out.version = req.version();
  out.keep_alive = req.keep_alive();
  out.target = target.path;
  out.map = &map;
  auto lr = std::make_shared<LocalizeRequest>();
  apply_query(target.query, *lr);
  const std::string boundary = upload_boundary(std::string(req[http::field::content_type]));
  if (req.body().empty()) {
    throw HttpError(http::status::bad_request,
                    "the request body is empty: send the scan file (LAS, PLY, PCD or XYZ)");
  }
  auto request = std::make_shared<Request>(std::move(req));
  const auto queued_at = Clock::now();
  const MapEntry* entry = &map;
  Metrics* metrics = &metrics_;
  const unsigned version = out.version;
  const bool keep_alive = out.keep_alive;
  const std::string path = out.target;
  out.job = [request, lr, boundary, queued_at, entry, metrics, version, keep_alive, path] {
    const double queue_ms = ms_since(queued_at);
    try {
      const auto& body = request->body();
      const std::string_view bytes(body.data(), body.size());
      Upload up;
      up.scan = bytes;
      if (!boundary.empty()) up = split_multipart(bytes, boundary, *lr);
      const auto t_decode = Clock::now();
      const io::ReadResult read = decode_scan(up, lr->format);
      const Trajectory trajectory = decode_trajectory(up);
      const double decode_ms = ms_since(t_decode);
      localize::LocalizationResult result;
      try {
        result = entry->localize(read.cloud, trajectory, lr->options);
      } catch (const localize::UnusableInput& e) {
        throw HttpError(http::status::unprocessable_entity, e.what());
      }
      if (result.map_name.empty()) result.map_name = entry->name;
      if (result.map_version.empty()) result.map_version = entry->version;
      metrics->record_stage("queue", queue_ms / 1000.0);
      metrics->record_stage("decode", decode_ms / 1000.0);
      for (const auto& s : result.timing) metrics->record_stage(s.stage, s.ms / 1000.0);
      Response res = json_response(
          http::status::ok,
          result_json(result, up.has_trajectory, {{"queue", queue_ms}, {"decode", decode_ms}}),
          version, keep_alive);
      name_map(res, entry);
      return res;
    } catch (const HttpError& e) {
      return problem(e, path, version, keep_alive, entry);
    } catch (const std::exception& e) {
      return problem(HttpError(http::status::internal_server_error,
                               std::string("localization failed: ") + e.what()),
                     path, version, keep_alive, entry);
    }
  };
  return out;
}

// An upload to localize is refused from its header when it could only fail: the map, the
// content type or the compute queue's room, so that its body is never buffered.
std::optional<Response> Handler::admit_upload(const RequestHeader& header,
                                              const ComputeRoom& room) const {
  if (header.method() != http::verb::post) return std::nullopt;
  const Target target = [&] {
    try {
      return parse_target(header.target());
    } catch (const HttpError&) {
      return Target{};  // route() answers it
    }
  }();
  if (target.path.rfind("/v1/maps/", 0) != 0 || map_path(target.path).second != "/localize")
    return std::nullopt;
  Routed routed;
  routed.target = target.path;
  routed.version = header.version();
  routed.keep_alive = false;  // the body stays unread
  try {
    routed.map = &named_map(target.path);
    upload_boundary(std::string(header[http::field::content_type]));
  } catch (const HttpError& e) {
    return problem(e, routed.target, routed.version, false, routed.map);
  }
  if (!room.available) return busy(routed, room.capacity);
  return std::nullopt;
}

Response Handler::busy(const Routed& routed, std::size_t queue_capacity) const {
  Response res = problem(
      HttpError(http::status::service_unavailable,
                "the compute queue is full (" + std::to_string(queue_capacity) +
                    " jobs waiting); retry after " + std::to_string(config_.retry_after_s) + " s"),
      routed.target, routed.version, routed.keep_alive, routed.map);
  res.set(http::field::retry_after, std::to_string(config_.retry_after_s));
  return res;
}

Response Handler::handle(Request&& request) const {
  Routed routed = route(std::move(request));
  if (routed.response) return std::move(*routed.response);
  return routed.job();
}

}  // namespace adit::server
