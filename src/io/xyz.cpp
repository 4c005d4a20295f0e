// XYZ / CSV / TXT / Leica PTS reader: one point per line, values separated by
// whitespace, commas, semicolons (then a decimal comma is allowed) or tabs; an optional
// header line of column names; '#' and '//' comment lines; PTS point-count lines.

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "byte_reader.hpp"
#include "cloud_builder.hpp"
#include "formats.hpp"
#include "xyz_tokens.hpp"

namespace adit::io::detail {

namespace {

using namespace xyz;

constexpr std::size_t at(Role r) {
  return static_cast<std::size_t>(r);
}

struct Pts {
  std::uint64_t total = 0, remaining = 0;
  std::size_t line = 0;  // where the current count was stated
};

}  // namespace

ReadResult read_xyz(std::span<const std::byte> data, const std::string& name) {
  std::string_view text = as_chars(data);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark
  if (text.find('\0') != std::string_view::npos)
    fail(name, "not a text XYZ/CSV file: it contains NUL bytes (binary data)");
  ReadResult result;
  result.format = Format::xyz;

  // column index of each role; SIZE_MAX when absent
  std::array<std::size_t, kRoles> column;
  column.fill(SIZE_MAX);
  bool have_columns = false;
  std::optional<CloudBuilder> builder;
  std::optional<Pts> pts;
  std::uint64_t data_lines = 0;
  std::size_t needed = 0;  // values every data line must have
  Tokens t;
  // Points to reserve for: one a line, and a point line takes at least 6 bytes ("1 2 3\n").
  const std::size_t estimate =
      std::min(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1,
               text.size() / 6 + 1);

  std::size_t line_no = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (is_comment(line)) continue;
    split(line, t);
    const auto where = [line_no] { return "line " + std::to_string(line_no); };

    // A Leica PTS count: one integer, first in the file or after a finished section.
    if (t.values.size() == 1 && ((!have_columns && !pts) || (pts && pts->remaining == 0))) {
      const auto count = parse_count(t.values[0]);
      if (!count)
        fail(name, where() + ": '" + std::string(t.values[0]) +
                       "' is neither a point (three or more values) nor a PTS point count");
      if (!pts) pts.emplace();
      pts->total += *count;
      pts->remaining = *count;
      pts->line = line_no;
      continue;
    }

    if (!have_columns) {
      const bool numeric = std::all_of(t.values.begin(), t.values.end(), [&](std::string_view v) {
        return parse_number(v, t.separator == ';').has_value();
      });
      if (!numeric) {  // a header of column names
        if (pts) fail(name, where() + ": '" + std::string(line.substr(0, 80)) + "' is not a point");
        for (std::size_t c = 0; c < t.values.size(); ++c) {
          const Role r = role_of(t.values[c]);
          auto& slot = column[at(r)];
          if (r != Role::none && slot == SIZE_MAX) slot = c;
          result.fields.emplace_back(t.values[c]);
        }
        const bool xyz = column[at(Role::x)] != SIZE_MAX && column[at(Role::y)] != SIZE_MAX &&
                         column[at(Role::z)] != SIZE_MAX;
        if (!xyz)
          fail(name, where() + ": neither numbers nor a header naming x, y and z columns ('" +
                         std::string(line.substr(0, 80)) + "'): not an XYZ/CSV point file");
        have_columns = true;
        continue;
      }
      // No header: x y z, and a fourth column is intensity.
      column[at(Role::x)] = 0, column[at(Role::y)] = 1, column[at(Role::z)] = 2;
      result.fields = {"x", "y", "z"};
      if (t.values.size() >= 4) {
        column[at(Role::intensity)] = 3;
        result.fields.emplace_back("intensity");
      }
      for (std::size_t c = result.fields.size(); c < t.values.size(); ++c)
        result.fields.push_back("column" + std::to_string(c + 1));
      have_columns = true;
    }
    if (!builder) {
      auto has = [&](Role r) { return column[at(r)] != SIZE_MAX; };
      builder.emplace(CloudBuilder::Attributes{.intensity = has(Role::intensity),
                                               .time = has(Role::time),
                                               .ring = has(Role::ring),
                                               .classification = has(Role::classification)});
      builder->reserve(estimate);
      for (std::size_t c : column)
        if (c != SIZE_MAX) needed = std::max(needed, c + 1);
      result.encoding = pts                  ? "Leica PTS"
                        : t.separator == ';' ? "text, semicolon separated"
                        : t.separator == ',' ? "text, comma separated"
                                             : "text, whitespace separated";
    }

    if (pts && pts->remaining == 0)
      fail(name, where() + ": more points than the PTS count of " + std::to_string(pts->total) +
                     " (line " + std::to_string(pts->line) + ") states");
    if (t.values.size() < needed)
      fail(name, where() + " has " + std::to_string(t.values.size()) + " value" +
                     (t.values.size() == 1 ? "" : "s") + ", needs " + std::to_string(needed));
    std::array<double, kRoles> v{};
    for (std::size_t r = 1; r < kRoles; ++r) {
      if (column[r] == SIZE_MAX) continue;
      const std::string_view tok = t.values[column[r]];
      const auto num = parse_number(tok, t.separator == ';');
      if (!num)
        fail(name, where() + ", column " + std::to_string(column[r] + 1) + ": '" +
                       std::string(tok.substr(0, 40)) + "' is not a number");
      v[r] = *num;
    }
    const double ring = v[at(Role::ring)];
    const double cls = v[at(Role::classification)];
    if (!(ring >= 0 && ring <= 65535 && ring == std::floor(ring)))
      fail(name, where() + ": ring " + std::to_string(ring) + " is not an integer in 0..65535");
    if (!(cls >= 0 && cls <= 255 && cls == std::floor(cls)))
      fail(name,
           where() + ": classification " + std::to_string(cls) + " is not an integer in 0..255");
    builder->add(v[at(Role::x)], v[at(Role::y)], v[at(Role::z)],
                 static_cast<float>(v[at(Role::intensity)]), v[at(Role::time)],
                 static_cast<std::uint16_t>(ring), static_cast<std::uint8_t>(cls));
    ++data_lines;
    if (pts) --pts->remaining;
  }

  if (pts && pts->remaining != 0)
    fail(name, "the PTS count on line " + std::to_string(pts->line) + " promises " +
                   std::to_string(pts->remaining) +
                   " more points than the file holds: truncated or the count is wrong");
  if (!have_columns && !pts) fail(name, "no points and no header: only comments or blank lines");
  if (!builder) {
    if (result.fields.empty()) result.fields = {"x", "y", "z"};
    result.encoding = pts ? "Leica PTS" : "text";
  }
  result.declared_points = pts ? pts->total : data_lines;
  result.dropped_nonfinite = builder ? builder->dropped() : 0;
  if (builder) result.cloud = builder->take();
  return result;
}

}  // namespace adit::io::detail
