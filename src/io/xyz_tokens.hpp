#pragma once
// Lines of XYZ/CSV/TXT/PTS text: splitting into values, parsing numbers, and the column
// names a header line may use.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace adit::io::detail::xyz {

enum class Role { none, x, y, z, intensity, time, ring, classification };
inline constexpr std::size_t kRoles = 8;

std::string_view trim(std::string_view s);

/// Blank lines and lines starting with '#' or '//' (after trimming).
bool is_comment(std::string_view s);

struct Tokens {
  std::vector<std::string_view> values;
  char separator = ' ';  ///< ' ' (spaces/tabs), ',' or ';' (then a decimal comma is allowed)
};

/// Splits on ';' if the line has one, else on ',', else on runs of spaces and tabs
/// (a double-quoted name may hold spaces). Delimited fields are trimmed; empty ones kept.
void split(std::string_view line, Tokens& t);

/// A whole token as a double (std::from_chars, locale-free; "nan" and "inf" included);
/// a leading '+' and, when `decimal_comma`, a ',' for the decimal point are accepted.
std::optional<double> parse_number(std::string_view s, bool decimal_comma);

/// A whole token as an unsigned integer (a PTS point count).
std::optional<std::uint64_t> parse_count(std::string_view s);

/// The role of a header name: x/easting/e, y/northing/n, z/height/elevation/h,
/// intensity/i/reflectance, time/t/timestamp/gps_time, ring/laser_id/beam/channel,
/// classification/class/label; case-insensitive, quotes and unit suffixes ("x[m]") ignored.
Role role_of(std::string_view name);

}  // namespace adit::io::detail::xyz
