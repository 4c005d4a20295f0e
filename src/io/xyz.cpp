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

// The reader's state between lines: the columns' roles once known, the PTS count, the cloud.
class XyzReader {
 public:
  XyzReader(std::string_view text, const std::string& name) : name_(name) {
    result_.format = Format::xyz;
    column_.fill(SIZE_MAX);
    // Points to reserve for: one a line, and a point line takes at least 6 bytes ("1 2 3\n").
    estimate_ = std::min(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1,
                         text.size() / 6 + 1);
  }

  void line(std::string_view line, std::size_t line_no) {
    if (is_comment(line)) return;
    split(line, t_);
    line_no_ = line_no;
    if (pts_count()) return;
    if (!have_columns_ && header(line)) return;
    if (!builder_) start_points();
    point();
  }

  ReadResult finish() {
    if (pts_ && pts_->remaining != 0)
      fail(name_, "the PTS count on line " + std::to_string(pts_->line) + " promises " +
                      std::to_string(pts_->remaining) +
                      " more points than the file holds: truncated or the count is wrong");
    if (!have_columns_ && !pts_)
      fail(name_, "no points and no header: only comments or blank lines");
    if (!builder_) {
      if (result_.fields.empty()) result_.fields = {"x", "y", "z"};
      result_.encoding = pts_ ? "Leica PTS" : "text";
    }
    result_.declared_points = pts_ ? pts_->total : data_lines_;
    result_.dropped_nonfinite = builder_ ? builder_->dropped() : 0;
    if (builder_) result_.cloud = builder_->take();
    return std::move(result_);
  }

 private:
  std::string where() const { return "line " + std::to_string(line_no_); }

  // A Leica PTS count: one integer, first in the file or after a finished section.
  bool pts_count() {
    if (t_.values.size() != 1 || !((!have_columns_ && !pts_) || (pts_ && pts_->remaining == 0)))
      return false;
    const auto count = parse_count(t_.values[0]);
    if (!count)
      fail(name_, where() + ": '" + std::string(t_.values[0]) +
                      "' is neither a point (three or more values) nor a PTS point count");
    if (!pts_) pts_.emplace();
    pts_->total += *count;
    pts_->remaining = *count;
    pts_->line = line_no_;
    return true;
  }

  // The first line that is not a count: a header of column names (true), or the first point,
  // whose columns are then x y z and a fourth intensity.
  bool header(std::string_view line) {
    have_columns_ = true;
    const bool numeric = std::all_of(t_.values.begin(), t_.values.end(), [&](std::string_view v) {
      return parse_number(v, t_.separator == ';').has_value();
    });
    if (numeric) {
      column_[at(Role::x)] = 0, column_[at(Role::y)] = 1, column_[at(Role::z)] = 2;
      result_.fields = {"x", "y", "z"};
      if (t_.values.size() >= 4) {
        column_[at(Role::intensity)] = 3;
        result_.fields.emplace_back("intensity");
      }
      for (std::size_t c = result_.fields.size(); c < t_.values.size(); ++c)
        result_.fields.push_back("column" + std::to_string(c + 1));
      return false;
    }
    if (pts_) fail(name_, where() + ": '" + std::string(line.substr(0, 80)) + "' is not a point");
    for (std::size_t c = 0; c < t_.values.size(); ++c) {
      const Role r = role_of(t_.values[c]);
      auto& slot = column_[at(r)];
      if (r != Role::none && slot == SIZE_MAX) slot = c;
      result_.fields.emplace_back(t_.values[c]);
    }
    if (column_[at(Role::x)] == SIZE_MAX || column_[at(Role::y)] == SIZE_MAX ||
        column_[at(Role::z)] == SIZE_MAX)
      fail(name_, where() + ": neither numbers nor a header naming x, y and z columns ('" +
                      std::string(line.substr(0, 80)) + "'): not an XYZ/CSV point file");
    return true;
  }

  void start_points() {
    auto has = [&](Role r) { return column_[at(r)] != SIZE_MAX; };
    builder_.emplace(CloudBuilder::Attributes{.intensity = has(Role::intensity),
                                              .time = has(Role::time),
                                              .ring = has(Role::ring),
                                              .classification = has(Role::classification)},
                     name_);
    builder_->reserve(estimate_);
    for (std::size_t c : column_)
      if (c != SIZE_MAX) needed_ = std::max(needed_, c + 1);
    result_.encoding = pts_                  ? "Leica PTS"
                       : t_.separator == ';' ? "text, semicolon separated"
                       : t_.separator == ',' ? "text, comma separated"
                                             : "text, whitespace separated";
  }

  void point() {
    if (pts_ && pts_->remaining == 0)
      fail(name_, where() + ": more points than the PTS count of " + std::to_string(pts_->total) +
                      " (line " + std::to_string(pts_->line) + ") states");
    if (t_.values.size() < needed_)
      fail(name_, where() + " has " + std::to_string(t_.values.size()) + " value" +
                      (t_.values.size() == 1 ? "" : "s") + ", needs " + std::to_string(needed_));
    std::array<double, kRoles> v{};
    for (std::size_t r = 1; r < kRoles; ++r) {
      if (column_[r] == SIZE_MAX) continue;
      const std::string_view tok = t_.values[column_[r]];
      const auto num = parse_number(tok, t_.separator == ';');
      if (!num)
        fail(name_, where() + ", column " + std::to_string(column_[r] + 1) + ": '" +
                        std::string(tok.substr(0, 40)) + "' is not a number");
      v[r] = *num;
    }
    const double ring = v[at(Role::ring)];
    const double cls = v[at(Role::classification)];
    if (!(ring >= 0 && ring <= 65535 && ring == std::floor(ring)))
      fail(name_, where() + ": ring " + std::to_string(ring) + " is not an integer in 0..65535");
    if (!(cls >= 0 && cls <= 255 && cls == std::floor(cls)))
      fail(name_,
           where() + ": classification " + std::to_string(cls) + " is not an integer in 0..255");
    builder_->add(v[at(Role::x)], v[at(Role::y)], v[at(Role::z)],
                  static_cast<float>(v[at(Role::intensity)]), v[at(Role::time)],
                  static_cast<std::uint16_t>(ring), static_cast<std::uint8_t>(cls));
    ++data_lines_;
    if (pts_) --pts_->remaining;
  }

  const std::string& name_;
  ReadResult result_;
  std::array<std::size_t, kRoles> column_;  // column of each role; SIZE_MAX when absent
  bool have_columns_ = false;
  std::optional<CloudBuilder> builder_;
  std::optional<Pts> pts_;
  std::uint64_t data_lines_ = 0;
  std::size_t needed_ = 0;  // values every data line must have
  std::size_t estimate_ = 0;
  std::size_t line_no_ = 0;
  Tokens t_;
};

}  // namespace

ReadResult read_xyz(std::span<const std::byte> data, const std::string& name) {
  std::string_view text = as_chars(data);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark
  if (text.find('\0') != std::string_view::npos)
    fail(name, "not a text XYZ/CSV file: it contains NUL bytes (binary data)");
  XyzReader reader(text, name);
  std::size_t line_no = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    reader.line(trim(text.substr(pos, end - pos)), ++line_no);
    pos = end + 1;
  }
  return reader.finish();
}

}  // namespace adit::io::detail
