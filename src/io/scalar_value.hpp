#pragma once
// Scalars as PCD and PLY store them: binary values of a declared type (either byte
// order) and decimal text tokens, read and written without locale or allocation.

#include <bit>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "byte_reader.hpp"

namespace adit::io::detail {

enum class Scalar : std::uint8_t { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64 };

constexpr std::size_t scalar_size(Scalar t) {
  switch (t) {
    case Scalar::i8:
    case Scalar::u8:
      return 1;
    case Scalar::i16:
    case Scalar::u16:
      return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32:
      return 4;
    case Scalar::i64:
    case Scalar::u64:
    case Scalar::f64:
      return 8;
  }
  return 0;
}

constexpr bool is_integer(Scalar t) {
  return t != Scalar::f32 && t != Scalar::f64;
}

/// The value at `p` (scalar_size(t) readable bytes) as a double.
inline double load_scalar(const std::byte* p, Scalar t, bool big_endian = false) {
  switch (t) {
    case Scalar::i8:
      return ByteReader::load<std::int8_t>(p, big_endian);
    case Scalar::u8:
      return ByteReader::load<std::uint8_t>(p, big_endian);
    case Scalar::i16:
      return ByteReader::load<std::int16_t>(p, big_endian);
    case Scalar::u16:
      return ByteReader::load<std::uint16_t>(p, big_endian);
    case Scalar::i32:
      return ByteReader::load<std::int32_t>(p, big_endian);
    case Scalar::u32:
      return ByteReader::load<std::uint32_t>(p, big_endian);
    case Scalar::i64:
      return static_cast<double>(ByteReader::load<std::int64_t>(p, big_endian));
    case Scalar::u64:
      return static_cast<double>(ByteReader::load<std::uint64_t>(p, big_endian));
    case Scalar::f32:
      return ByteReader::load<float>(p, big_endian);
    case Scalar::f64:
      return ByteReader::load<double>(p, big_endian);
  }
  return 0.0;
}

/// A whole token as a number ("nan" and "inf" included, one leading '+' allowed);
/// nullopt when the token is empty or has anything after the number.
inline std::optional<double> parse_number(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  double v = 0.0;
  const char* end = token.data() + token.size();
  const auto r = std::from_chars(token.data(), end, v);
  if (token.empty() || r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return v;
}

/// A whole token as a non-negative integer count; nullopt otherwise (or on overflow).
inline std::optional<std::uint64_t> parse_count(std::string_view token) {
  std::uint64_t v = 0;
  const char* end = token.data() + token.size();
  const auto r = std::from_chars(token.data(), end, v);
  if (token.empty() || r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return v;
}

/// Splits at spaces and tabs into `out` (cleared first).
inline void split_words(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

/// Removes trailing spaces, tabs and carriage returns (CRLF files).
inline std::string_view trim_right(std::string_view s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// `s` cut to `max` characters with non-printable bytes shown as '?', for messages.
inline std::string printable(std::string_view s, std::size_t max = 40) {
  std::string out;
  for (const char c : s.substr(0, max))
    out +=
        (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f) ? c : '?';
  if (s.size() > max) out += "...";
  return out;
}

/// a * b, or nullopt when it overflows 64 bits.
inline std::optional<std::uint64_t> checked_mul(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
  return r;
}

/// Appends `v` in the given byte order.
template <class T>
void append_binary(std::string& out, T v, bool big_endian = false) {
  char tmp[sizeof(T)];
  std::memcpy(tmp, &v, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big))
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(tmp[i], tmp[sizeof(T) - 1 - i]);
  out.append(tmp, sizeof(T));
}

/// Appends the shortest decimal text that reads back to exactly `v`.
template <class T>
void append_text(std::string& out, T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace adit::io::detail
