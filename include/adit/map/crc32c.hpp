#pragma once
// CRC-32C (Castagnoli), the checksum of every map package section and of the whole file.

#include <cstddef>
#include <cstdint>
#include <span>

namespace adit::map {

/// CRC-32C of `data`, continuing from `crc` (0 to start).
std::uint32_t crc32c(std::span<const std::byte> data, std::uint32_t crc = 0);

}  // namespace adit::map
