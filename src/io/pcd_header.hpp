#pragma once
// The header of a PCD file (PCL's Point Cloud Data format, versions .5 to 0.7):
// fields with their types and counts, point counts, and where the data starts.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "point_slots.hpp"
#include "scalar_value.hpp"

namespace adit::io::detail {

enum class PcdData { ascii, binary, binary_compressed };

struct PcdField {
  std::string name;
  Scalar type = Scalar::f32;
  std::uint64_t count = 1;   ///< values per point (COUNT)
  std::uint64_t offset = 0;  ///< byte offset inside a point record
  std::optional<Slot> slot;  ///< cloud attribute it fills, if any (only when count == 1)
  double scale = 1.0;        ///< applied to the value (integer `t` is nanoseconds)
  std::uint64_t bytes() const { return scalar_size(type) * count; }
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  std::uint64_t record_size = 0;       ///< bytes per point, sum of size * count
  std::uint64_t values_per_point = 0;  ///< sum of counts (ascii columns)
  PcdData data = PcdData::ascii;
  std::size_t data_offset = 0;  ///< first byte after the DATA line
  std::size_t data_line = 0;    ///< 1-based line number of the DATA line
};

/// Parses and validates the header; throws ReadError naming `name` and the problem
/// (unknown keyword or type, missing x/y/z, POINTS vs WIDTH x HEIGHT, no DATA line).
PcdHeader parse_pcd_header(std::string_view text, const std::string& name);

std::string_view pcd_data_name(PcdData d);

}  // namespace adit::io::detail
