#include "adit/geo/control_points.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <set>

namespace adit::geo {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = line.find(',', pos);
    cells.push_back(trim(line.substr(pos, end == std::string_view::npos ? end : end - pos)));
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return cells;
}

std::optional<double> number(std::string_view s) {
  double v = 0.0;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool truthy(std::string_view s, const std::string& where) {
  const std::string v = lower(s);
  if (v == "1" || v == "true" || v == "yes" || v == "check" || v == "y") return true;
  if (v.empty() || v == "0" || v == "false" || v == "no" || v == "control" || v == "n")
    return false;
  throw GeorefError(where + ": check column holds '" + std::string(s) +
                    "' (expected 1/0, true/false, yes/no)");
}

}  // namespace

std::vector<ControlPoint> parse_control_points(std::string_view text, const std::string& name) {
  // Column indices of id, x, y, z, E, N, H, check (-1: absent).
  std::array<int, 8> col{0, 1, 2, 3, 4, 5, 6, 7};
  bool have_check = false;
  bool first = true;
  std::size_t need = 7;  // cells a row must have: up to the last column read
  std::vector<ControlPoint> points;
  std::set<std::string> ids;
  std::size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty() || trim(line).front() == '#') continue;
    const auto cells = split(line);
    const std::string where = name + ":" + std::to_string(line_no);
    if (first) {
      first = false;
      if (cells.size() >= 2 && !number(cells[1])) {  // a header
        static constexpr std::array<std::string_view, 8> kNames{"id", "x", "y", "z",
                                                                "e",  "n", "h", "check"};
        col.fill(-1);
        for (std::size_t c = 0; c < cells.size(); ++c) {
          const std::string h = lower(cells[c]);
          for (std::size_t k = 0; k < kNames.size(); ++k) {
            if (h == kNames[k] || (k == 4 && h == "easting") || (k == 5 && h == "northing") ||
                (k == 6 && (h == "height" || h == "elevation"))) {
              if (col[k] != -1) throw GeorefError(where + ": column '" + h + "' appears twice");
              col[k] = static_cast<int>(c);
            }
          }
        }
        for (std::size_t k = 0; k < 7; ++k) {
          if (col[k] == -1)
            throw GeorefError(where + ": header has no column '" + std::string(kNames[k]) +
                              "' (expected id,x,y,z,E,N,H[,check])");
        }
        have_check = col[7] != -1;
        need = static_cast<std::size_t>(*std::max_element(col.begin(), col.end())) + 1;
        continue;
      }
      have_check = cells.size() >= 8;
      need = have_check ? 8u : 7u;
    }
    if (cells.size() < need)
      throw GeorefError(where + ": expected " + std::to_string(need) + " columns (id,x,y,z,E,N,H" +
                        (have_check ? ",check" : "") + " as the header orders them), got " +
                        std::to_string(cells.size()));
    ControlPoint p;
    p.id = std::string(cells[col[0]]);
    if (p.id.empty()) throw GeorefError(where + ": empty id");
    for (int k = 0; k < 6; ++k) {
      const auto v = number(cells[col[k + 1]]);
      if (!v)
        throw GeorefError(where + ": '" + std::string(cells[col[k + 1]]) + "' is not a number");
      (k < 3 ? p.map : p.grid)[k % 3] = *v;
    }
    if (have_check) p.check = truthy(cells[col[7]], where);
    if (!ids.insert(p.id).second)
      throw GeorefError(where + ": duplicate control point id '" + p.id + "'");
    points.push_back(std::move(p));
  }
  if (points.empty()) throw GeorefError(name + ": no control points");
  return points;
}

}  // namespace adit::geo
