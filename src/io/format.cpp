#include "adit/io/format.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "byte_reader.hpp"

namespace adit::io {

std::string_view format_name(Format f) {
  switch (f) {
    case Format::pcd:
      return "pcd";
    case Format::ply:
      return "ply";
    case Format::las:
      return "las";
    case Format::laz:
      return "laz";
    case Format::e57:
      return "e57";
    case Format::xyz:
      return "xyz";
  }
  return "unknown";
}

std::optional<Format> parse_format(std::string_view name) {
  std::string n(name);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  if (!n.empty() && n.front() == '.') n.erase(0, 1);
  if (n == "pcd") return Format::pcd;
  if (n == "ply") return Format::ply;
  if (n == "las") return Format::las;
  if (n == "laz") return Format::laz;
  if (n == "e57") return Format::e57;
  if (n == "xyz" || n == "csv" || n == "txt" || n == "pts") return Format::xyz;
  return std::nullopt;
}

namespace {

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// Text that could be an XYZ/CSV table: printable ASCII and whitespace only.
bool looks_like_text(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7f);
  });
}

}  // namespace

std::optional<Format> detect_format(std::span<const std::byte> head) {
  const std::string_view s = detail::as_chars(head);
  if (starts_with(s, "LASF")) {
    // LAZ is LAS whose point data record format has bit 7 (or 6, old LASzip) set.
    if (s.size() > 104) {
      const auto pdrf = static_cast<unsigned char>(s[104]);
      if (pdrf & 0xC0) return Format::laz;
    }
    return Format::las;
  }
  if (starts_with(s, "ASTM-E57")) return Format::e57;
  if (starts_with(s, "ply\n") || starts_with(s, "ply\r\n")) return Format::ply;
  // PCD: optional comment lines, then VERSION/FIELDS.
  std::string_view rest = s;
  while (starts_with(rest, "#")) {
    const auto nl = rest.find('\n');
    if (nl == std::string_view::npos) break;
    rest.remove_prefix(nl + 1);
  }
  if (starts_with(rest, "VERSION") || starts_with(rest, "FIELDS")) return Format::pcd;
  if (starts_with(s, "# .PCD")) return Format::pcd;
  if (looks_like_text(s)) return Format::xyz;
  return std::nullopt;
}

}  // namespace adit::io
