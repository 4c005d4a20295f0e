#pragma once
// Reading point clouds from files or memory. Every reader bounds-checks each byte it
// touches and refuses malformed input with adit::io::ReadError naming the file and
// the problem; no reader allocates more than the input can actually hold.
//
// Non-finite coordinates (NaN/Inf, e.g. the holes of an organized PCD) are dropped
// and counted in ReadResult::dropped_nonfinite; they never reach the cloud.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "adit/cloud.hpp"
#include "adit/io/format.hpp"

namespace adit::io {

/// A file that could not be read; what() names the file and what is wrong with it.
class ReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The file is in a format Adit recognises but cannot read (LAZ, E57); what() says
/// what to convert it to.
class UnsupportedFormat : public ReadError {
 public:
  using ReadError::ReadError;
};

struct ReadResult {
  PointCloud cloud;
  Format format = Format::xyz;
  std::string encoding;  ///< e.g. "binary_compressed", "binary_little_endian 1.0", "LAS 1.4 PDRF 6"
  std::vector<std::string> fields;  ///< every field/property/column the file declares
  std::uint64_t declared_points =
      0;  ///< the count the header states (points read for header-less text)
  std::uint64_t dropped_nonfinite = 0;
};

/// Reads a whole file. `format` overrides detection.
ReadResult read_cloud(const std::filesystem::path& path, std::optional<Format> format = {});

/// Reads from memory (e.g. an HTTP body). `name` appears in error messages.
ReadResult read_cloud(std::span<const std::byte> data, const std::string& name,
                      std::optional<Format> format = {});

}  // namespace adit::io
