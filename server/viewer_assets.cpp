#include "viewer_assets.hpp"

#include <fstream>
#include <sstream>

#include "problem.hpp"

namespace adit::server {
namespace {

constexpr std::string_view kUiPrefix = "/ui/";
constexpr std::string_view kVendorPrefix = "/vendor/three/";

// Everything the page loads comes from this origin; scripts are modules from 'self'.
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; "
    "connect-src 'self'; frame-ancestors 'none'";

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// A relative path of plain segments: no empty, '.', '..' or hidden segment, no backslash.
bool safe_relative(std::string_view rel) {
  if (rel.empty() || rel.size() > 256) return false;
  std::size_t start = 0;
  while (start <= rel.size()) {
    const std::size_t end = std::min(rel.find('/', start), rel.size());
    const std::string_view seg = rel.substr(start, end - start);
    if (seg.empty() || seg.front() == '.') return false;
    for (const char c : seg) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.';
      if (!ok) return false;
    }
    start = end + 1;
  }
  return true;
}

Response file_response(std::string body, std::string_view name, std::string_view cache,
                       unsigned version, bool keep_alive) {
  Response res{http::status::ok, version};
  res.set(http::field::server, kServerName);
  res.set(http::field::content_type, media_type_of(name));
  res.set(http::field::cache_control, cache);
  res.set("X-Content-Type-Options", "nosniff");
  if (ends_with(name, ".html")) res.set("Content-Security-Policy", kContentSecurityPolicy);
  res.keep_alive(keep_alive);
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

}  // namespace

std::string_view media_type_of(std::string_view name) {
  if (ends_with(name, ".html")) return "text/html; charset=utf-8";
  if (ends_with(name, ".js")) return "text/javascript; charset=utf-8";
  if (ends_with(name, ".css")) return "text/css; charset=utf-8";
  if (ends_with(name, ".json")) return "application/json";
  if (ends_with(name, ".svg")) return "image/svg+xml";
  if (ends_with(name, ".png")) return "image/png";
  return "application/octet-stream";
}

ViewerAssets::ViewerAssets(ViewerConfig config) : config_(std::move(config)) {}

bool ViewerAssets::handles(std::string_view path) {
  return path == "/" || path == "/index.html" || path.rfind(kUiPrefix, 0) == 0 ||
         path.rfind(kVendorPrefix, 0) == 0;
}

Response ViewerAssets::serve(const std::string& path, unsigned version, bool keep_alive) const {
  if (path.rfind(kVendorPrefix, 0) == 0) {
    return vendor(path.substr(kVendorPrefix.size()), version, keep_alive);
  }
  const std::string name =
      path.rfind(kUiPrefix, 0) == 0 ? path.substr(kUiPrefix.size()) : std::string("index.html");
  for (const auto& a : embedded_assets()) {
    if (a.name == name)
      return file_response(std::string(a.bytes), name, "no-cache", version, keep_alive);
  }
  throw HttpError(http::status::not_found, "the viewer has no file '" + name + "'");
}

Response ViewerAssets::vendor(const std::string& relative, unsigned version,
                              bool keep_alive) const {
  if (!safe_relative(relative) || !ends_with(relative, ".js")) {
    throw HttpError(http::status::not_found,
                    "'" + relative +
                        "' is not a three.js file this server serves (.js files "
                        "below the three.js root only)");
  }
  const std::filesystem::path file = config_.three_root / relative;
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || !std::filesystem::is_regular_file(file, ec)) {
    throw HttpError(http::status::not_found,
                    "three.js file '" + relative +
                        "' is not under this server's three.js root (the operator installs "
                        "Debian's libjs-three or starts adit-server with --three-root DIR)");
  }
  if (size > config_.max_file_bytes) {
    throw HttpError(http::status::not_found, "'" + relative + "' is larger than " +
                                                 std::to_string(config_.max_file_bytes) +
                                                 " bytes; not served");
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in) throw HttpError(http::status::not_found, "'" + relative + "' cannot be read");
  return file_response(std::move(s).str(), relative, "public, max-age=86400", version, keep_alive);
}

}  // namespace adit::server
