#pragma once
// Point cloud file formats: names, and detection from a file's first bytes.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace adit::io {

enum class Format { pcd, ply, las, laz, e57, xyz };

std::string_view format_name(Format f);

/// Parses a caller's format name ("pcd", "PLY", "las", "laz", "e57", "xyz", "csv",
/// "txt", "pts"); nullopt for anything else.
std::optional<Format> parse_format(std::string_view name);

/// Detects the format from the first bytes of a file (at least 512 when the file is
/// that long). Returns nullopt when the bytes match no supported format.
std::optional<Format> detect_format(std::span<const std::byte> head);

}  // namespace adit::io
