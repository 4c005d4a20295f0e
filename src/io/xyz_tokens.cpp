#include "xyz_tokens.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstring>
#include <initializer_list>
#include <string>

namespace adit::io::detail::xyz {

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

}  // namespace

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

void split(std::string_view line, Tokens& t) {
  t.values.clear();
  t.separator = line.find(';') != std::string_view::npos   ? ';'
                : line.find(',') != std::string_view::npos ? ','
                                                           : ' ';
  if (t.separator == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_space(line[i])) ++i;
      const std::size_t start = i;
      if (i < line.size() && line[i] == '"') {  // a quoted name may hold spaces
        const std::size_t close = line.find('"', i + 1);
        i = close == std::string_view::npos ? line.size() : close + 1;
      }
      while (i < line.size() && !is_space(line[i])) ++i;
      if (i > start) t.values.push_back(line.substr(start, i - start));
    }
    return;
  }
  for (std::size_t start = 0;;) {
    const std::size_t end = line.find(t.separator, start);
    t.values.push_back(trim(line.substr(start, end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
}

std::optional<double> parse_number(std::string_view s, bool decimal_comma) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.size() > 64) return std::nullopt;
  std::array<char, 64> buf{};
  std::memcpy(buf.data(), s.data(), s.size());
  if (decimal_comma) std::replace(buf.begin(), buf.begin() + s.size(), ',', '.');
  double v = 0;
  const auto [end, ec] = std::from_chars(buf.data(), buf.data() + s.size(), v);
  if (ec != std::errc() || end != buf.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> parse_count(std::string_view s) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

Role role_of(std::string_view raw) {
  std::string n;
  for (char c : raw) {
    if (c == '"' || c == '\'') continue;
    if (c == '[' || c == '(') break;  // "x[m]", "height (m)"
    n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  n = std::string(trim(n));
  auto any = [&n](std::initializer_list<const char*> names) {
    return std::any_of(names.begin(), names.end(), [&n](const char* m) { return n == m; });
  };
  if (any({"x", "easting", "east", "e"})) return Role::x;
  if (any({"y", "northing", "north", "n"})) return Role::y;
  if (any({"z", "height", "elevation", "elev", "h", "altitude", "alt"})) return Role::z;
  if (any({"intensity", "i", "reflectance", "reflectivity", "amplitude", "scalar_intensity"}))
    return Role::intensity;
  if (any({"time", "t", "timestamp", "gps_time", "gpstime"})) return Role::time;
  if (any({"ring", "laser_id", "beam", "channel"})) return Role::ring;
  if (any({"classification", "class", "label"})) return Role::classification;
  return Role::none;
}

bool is_comment(std::string_view s) {
  return s.empty() || s.front() == '#' || s.substr(0, 2) == "//";
}

}  // namespace adit::io::detail::xyz
