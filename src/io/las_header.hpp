#pragma once
// The LAS public header block, read and checked: version, sizes, offsets, record format
// and length, scale and offset, and the legacy and 64-bit point counts.

#include <cstdint>
#include <string>
#include <string_view>

#include "byte_reader.hpp"

namespace adit::io::detail::las {

struct Header {
  int minor = 0;
  std::uint16_t global_encoding = 0;
  std::size_t header_size = 0;
  std::size_t offset_to_points = 0;
  std::uint32_t vlr_count = 0;
  int point_format = 0;
  std::size_t record_length = 0;
  std::uint64_t point_count = 0;
  double scale[3] = {1, 1, 1};
  double offset[3] = {0, 0, 0};
  std::uint64_t waveform_start = 0;
  std::uint64_t first_evlr = 0;
  std::uint32_t evlr_count = 0;
};

/// Reads the header and refuses what cannot be right on its own (bad signature or
/// version, sizes below the version's minimum, offsets past the end, unknown point
/// format, short records, zero or non-finite scales, disagreeing point counts, LAZ).
Header read_header(ByteReader& r);

/// Throws UnsupportedFormat saying the file is LAZ and to decompress it to LAS.
[[noreturn]] void refuse_laz(const std::string& name, const std::string& why);

/// A fixed-size char field up to its first NUL.
std::string_view fixed_string(std::span<const std::byte> s);

/// `s` with bytes outside printable ASCII replaced by '?', for error messages.
std::string printable(std::string_view s);

}  // namespace adit::io::detail::las
