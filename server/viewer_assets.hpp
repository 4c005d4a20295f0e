#pragma once
// The web viewer's static files. The page itself (web/*: HTML, JS, CSS) is compiled into
// the binary (viewer_embedded.cpp, generated from web/ by embed_web.cmake), so the server
// needs nothing beside its binary but three.js, which it reads from Debian's libjs-three
// (`--three-root`, default /usr/share/javascript/three). No CDN and no other origin:
// every file the page loads comes from this server.
//
// Routes: GET / (index.html), GET /ui/{file} (the embedded files), GET /vendor/three/{path}
// (files under the three.js root: .js only, no '..', no hidden names). They carry no map
// data, so they are public even when the server has a token; the page asks for it.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "http_types.hpp"

namespace adit::server {

struct ViewerConfig {
  std::filesystem::path three_root = "/usr/share/javascript/three";  ///< Debian's libjs-three
  std::size_t max_file_bytes = std::size_t{16} << 20;  ///< larger vendor files are refused
};

/// One file compiled into the binary.
struct EmbeddedAsset {
  std::string_view name;  ///< path below web/, e.g. "index.html"
  std::string_view bytes;
};

/// Every file of web/, by name (generated at build time).
std::span<const EmbeddedAsset> embedded_assets();

/// The media type of a file name by its extension ("application/octet-stream" if unknown).
std::string_view media_type_of(std::string_view name);

class ViewerAssets {
 public:
  explicit ViewerAssets(ViewerConfig config = {});

  /// True for the paths this class answers (/, /index.html, /ui/..., /vendor/three/...).
  static bool handles(std::string_view path);

  /// The file for a GET of `path` (one handles() accepts); throws HttpError 404 naming
  /// what is missing (an unknown file, or three.js not installed at three_root).
  Response serve(const std::string& path, unsigned version, bool keep_alive) const;

 private:
  Response vendor(const std::string& relative, unsigned version, bool keep_alive) const;

  ViewerConfig config_;
};

}  // namespace adit::server
