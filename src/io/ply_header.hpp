#pragma once
// The header of a PLY file: its format, and its elements with their scalar and list
// properties, in file order.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "scalar_value.hpp"

namespace adit::io::detail {

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

struct PlyProperty {
  std::string name;
  Scalar type = Scalar::f32;         ///< value type (of each item, for a list)
  std::optional<Scalar> list_count;  ///< set for list properties: the count's type
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  bool has_lists() const {
    for (const auto& p : properties)
      if (p.list_count) return true;
    return false;
  }
  /// Bytes per item when it has no list properties.
  std::uint64_t scalar_bytes() const {
    std::uint64_t n = 0;
    for (const auto& p : properties) n += scalar_size(p.type);
    return n;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  ///< first byte after the end_header line
  std::size_t data_line = 0;    ///< 1-based line number of end_header
  /// From a "comment adit_origin X Y Z" line (written by Adit with float offsets):
  /// added to the vertex coordinates.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
};

/// Parses the header; throws ReadError naming `name` and the problem.
PlyHeader parse_ply_header(std::string_view text, const std::string& name);

std::string_view ply_format_name(PlyFormat f);

/// The type a PLY header names ("float", "float32", "uchar", ...), nullopt if none.
std::optional<Scalar> ply_type(std::string_view word);

/// The name a PLY header uses for a type.
std::string_view ply_type_name(Scalar t);

}  // namespace adit::io::detail
