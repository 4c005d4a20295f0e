#pragma once
// The .adm byte layout (see include/adit/map/package.hpp), shared by writer, loader and
// verifier.

#include <bit>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "adit/map/package.hpp"

namespace adit::map::detail {

static_assert(std::endian::native == std::endian::little, "the .adm format is little-endian");

inline constexpr char kMagic[8] = {'A', 'D', 'I', 'T', 'M', 'A', 'P', '\0'};
inline constexpr char kEndMagic[8] = {'A', 'D', 'I', 'T', 'E', 'N', 'D', '\0'};
inline constexpr std::uint64_t kAlign = 64;
inline constexpr std::uint32_t kMaxSections = 64;

enum class DType : std::uint32_t { f32 = 1, u8 = 2 };

struct FileHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t header_bytes;  ///< sizeof(FileHeader)
  std::uint64_t file_size;
  std::uint64_t table_offset;
  std::uint64_t json_offset;
  std::uint64_t json_size;
  std::uint32_t section_count;
  std::uint32_t table_crc;
  std::uint32_t json_crc;
  std::uint32_t header_crc;  ///< CRC-32C of the 60 bytes before it
};
static_assert(sizeof(FileHeader) == 64);

struct SectionEntry {
  char name[16];  ///< NUL-terminated
  std::uint32_t dtype;
  std::uint32_t components;
  std::uint64_t count;
  std::uint64_t offset;
  std::uint64_t size;
  std::uint32_t crc;
  std::uint32_t reserved0;
  std::uint64_t reserved1;
};
static_assert(sizeof(SectionEntry) == 64);

struct Footer {
  char magic[8];
  std::uint32_t file_crc;    ///< CRC-32C of every byte before the footer: the version id
  std::uint32_t footer_crc;  ///< CRC-32C of the 12 bytes before it
};
static_assert(sizeof(Footer) == 16);

inline std::uint64_t align_up(std::uint64_t v) {
  return (v + kAlign - 1) / kAlign * kAlign;
}

struct Layout {
  FileHeader header{};
  std::vector<SectionEntry> sections;
  Footer footer{};
  std::span<const std::byte> json;
};

/// Follows and checks the structure of a package's bytes. With `checks` == nullptr every
/// checksum mismatch throws PackageError; otherwise each checksum is recorded there and
/// only structural problems throw. `name` (the file) starts every message.
Layout parse_layout(std::span<const std::byte> bytes, const std::string& name,
                    std::vector<ChecksumCheck>* checks);

std::string section_name(const SectionEntry& s);

/// 1 where a descriptor (column) is valid, i.e. not all zero; the FPFH index skips the rest.
std::vector<std::uint8_t> valid_features(const Eigen::Ref<const registration::Features>& f);

/// The FPFH index config as the JSON header records it, and back (nullopt when `j` is not
/// a config this version knows).
nlohmann::json index_config_json(const registration::FeatureIndexConfig& c);
std::optional<registration::FeatureIndexConfig> index_config_from_json(const nlohmann::json& j);
std::string_view dtype_name(std::uint32_t dtype);

}  // namespace adit::map::detail
