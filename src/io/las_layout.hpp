#pragma once
// Byte layout of ASPRS LAS 1.0-1.4 files (LAS 1.4 R15): the public header block, the
// (extended) variable length record headers and the point data record formats 0-10.
// Shared by the LAS reader and writer; offsets are from the start of the file or record.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace adit::io::detail::las {

inline constexpr std::string_view kSignature = "LASF";

// Public header block offsets.
namespace hdr {
inline constexpr std::size_t global_encoding = 6;
inline constexpr std::size_t version_major = 24;
inline constexpr std::size_t version_minor = 25;
inline constexpr std::size_t system_identifier = 26;    // char[32]
inline constexpr std::size_t generating_software = 58;  // char[32]
inline constexpr std::size_t creation_day = 90;
inline constexpr std::size_t creation_year = 92;
inline constexpr std::size_t header_size = 94;
inline constexpr std::size_t offset_to_points = 96;
inline constexpr std::size_t number_of_vlrs = 100;
inline constexpr std::size_t point_format = 104;
inline constexpr std::size_t record_length = 105;
inline constexpr std::size_t legacy_point_count = 107;
inline constexpr std::size_t legacy_points_by_return = 111;  // uint32[5]
inline constexpr std::size_t scale = 131;                    // double[3] x y z
inline constexpr std::size_t offset = 155;                   // double[3] x y z
inline constexpr std::size_t max_x = 179;             // then min_x, max_y, min_y, max_z, min_z
inline constexpr std::size_t waveform_start = 227;    // LAS 1.3+: uint64
inline constexpr std::size_t first_evlr = 235;        // LAS 1.4: uint64
inline constexpr std::size_t number_of_evlrs = 243;   // LAS 1.4: uint32
inline constexpr std::size_t point_count = 247;       // LAS 1.4: uint64
inline constexpr std::size_t points_by_return = 255;  // LAS 1.4: uint64[15]
}  // namespace hdr

/// Smallest public header block of each minor version (1.0-1.2: 227, 1.3: 235, 1.4: 375).
constexpr std::size_t min_header_size(int minor) {
  return minor >= 4 ? 375 : minor == 3 ? 235 : 227;
}

inline constexpr std::size_t kVlrHeaderSize =
    54;  // reserved, user id[16], id, u16 length, description[32]
inline constexpr std::size_t kEvlrHeaderSize = 60;  // as a VLR but with a u64 length

// Global encoding bits.
inline constexpr std::uint16_t kWaveformInternal = 1u << 1;
inline constexpr std::uint16_t kWktCrs = 1u << 4;

// Well-known records.
inline constexpr std::string_view kProjectionUser = "LASF_Projection";
inline constexpr std::uint16_t kGeoKeyDirectory = 34735;
inline constexpr std::uint16_t kOgcWkt = 2112;
inline constexpr std::string_view kLaszipUser = "laszip encoded";
inline constexpr std::uint16_t kLaszipRecord = 22204;

// GeoTIFF keys.
inline constexpr std::uint16_t kGtModelType = 1024;
inline constexpr std::uint16_t kGtRasterType = 1025;
inline constexpr std::uint16_t kGeographicType = 2048;
inline constexpr std::uint16_t kProjectedCsType = 3072;
inline constexpr std::uint16_t kProjLinearUnits = 3076;

/// Where the fields the reader and writer use sit inside a point data record.
struct PointLayout {
  std::size_t min_length = 0;  ///< base record length of the format
  bool extended = false;       ///< formats 6-10: 4-bit returns, full classification byte
  int gps_time = -1;           ///< offset of the GPS time double, -1 when absent
  int rgb = -1;                ///< offset of red/green/blue uint16, -1 when absent
  int nir = -1;                ///< offset of near infrared uint16, -1 when absent
  int wave = -1;               ///< offset of the 29-byte wave packet, -1 when absent
};

inline constexpr int kMaxPointFormat = 10;

constexpr PointLayout point_layout(int format) {
  constexpr std::array<PointLayout, 11> table{{
      {20, false, -1, -1, -1, -1},  // 0
      {28, false, 20, -1, -1, -1},  // 1
      {26, false, -1, 20, -1, -1},  // 2
      {34, false, 20, 28, -1, -1},  // 3
      {57, false, 20, -1, -1, 28},  // 4
      {63, false, 20, 28, -1, 34},  // 5
      {30, true, 22, -1, -1, -1},   // 6
      {36, true, 22, 30, -1, -1},   // 7
      {38, true, 22, 30, 36, -1},   // 8
      {59, true, 22, -1, -1, 30},   // 9
      {67, true, 22, 30, 36, 38},   // 10
  }};
  return table[static_cast<std::size_t>(format)];
}

// Offsets common to every format.
inline constexpr std::size_t kIntensity = 12;
inline constexpr std::size_t kReturnByte = 14;
inline constexpr std::size_t kLegacyClassification = 15;    // formats 0-5: low 5 bits
inline constexpr std::size_t kExtendedClassification = 16;  // formats 6-10: whole byte

}  // namespace adit::io::detail::las
