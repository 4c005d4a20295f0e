#pragma once
// The map package (.adm): one versioned, checksummed binary file that a server loads.
//
// Layout (little-endian; every offset a multiple of 64):
//   file header    64 bytes: magic "ADITMAP\0", format version, file size, offsets and
//                  CRC-32C of the section table and JSON header, CRC of the header itself
//   section table  64 bytes a section: name, element type, components, count, offset,
//                  size, CRC-32C of the section's bytes
//   JSON header    CRS (code, name, WKT), origin (grid coordinates of the map frame's
//                  0,0,0, double), build parameters, counts, bounds, provenance, zones
//   sections       points (f32 x3), normals (f32 x3), fpfh (f32 x33), viewpoints (f32 x3),
//                  occupancy (OctoMap binary stream, bytes), fpfh_index (the FPFH index's
//                  tree structure, FeatureIndex::serialize bytes; its config in the JSON)
//   footer         16 bytes: "ADITEND\0", CRC-32C of every byte before the footer (the
//                  map's version id), CRC of the footer's first 12 bytes
// Loading maps the file, checks every field and checksum, and exposes the arrays as
// spans into the mapping (no copy, nothing recomputed); the FPFH index is restored from its
// stored trees (rebuilt only when the loader asks for another index config), the 3-D point
// index and the occupancy octree are built once at load.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "adit/geo/crs.hpp"
#include "adit/map/zones.hpp"
#include "adit/registration/feature_matching.hpp"
#include "adit/registration/point_index.hpp"
#include "adit/registration/types.hpp"

namespace adit::map {

inline constexpr std::uint32_t kFormatVersion = 1;

/// A package that cannot be written or read (corrupt, truncated, wrong version, ...);
/// what() names the file and the problem.
class PackageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything a package holds, as `adit-map pack` builds it. Points, normals and
/// viewpoints are in the map frame (offsets from `origin`, grid axes, metres).
struct MapContents {
  std::string crs;                                   ///< a Crs spelling (its code)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< grid E, N, H of the map frame's 0,0,0
  registration::Points points;
  registration::Normals normals;     ///< oriented, unit length
  registration::Features features;   ///< FPFH, 33 x points.size()
  registration::Points viewpoints;   ///< sensor positions used to orient normals (may be empty)
  std::vector<std::byte> occupancy;  ///< octomap::OcTree::writeBinary stream (may be empty)
  /// The FPFH index stored with the features, so loading restores it instead of building
  /// it; nullopt stores none. Loaders asking for this config restore it.
  std::optional<registration::FeatureIndexConfig> feature_index =
      registration::FeatureIndexConfig{};
  std::vector<Zone> zones;
  std::string build_json = "{}";       ///< build parameters (a JSON object)
  std::string provenance_json = "{}";  ///< input files, georef residuals (a JSON object)
};

/// Writes the package atomically (to PATH.part, then renamed). Throws PackageError when
/// the contents are inconsistent (sizes, non-finite values, bad CRS, invalid zones) or
/// the file cannot be written.
void write_package(const std::filesystem::path& path, const MapContents& contents);

struct SectionInfo {
  std::string name;
  std::string type;  ///< "f32" or "u8"
  std::uint32_t components = 0;
  std::uint64_t count = 0;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;  ///< bytes
  std::uint32_t crc = 0;
};

struct LoadOptions {
  bool build_point_index = true;    ///< the 3-D kd-tree over the points
  bool build_feature_index = true;  ///< the FPFH index (registration::FeatureIndex)
  registration::FeatureIndexConfig feature_index;
  bool load_occupancy = true;  ///< deserialize the OctoMap (when the package has one)
};

enum class Occupancy : std::uint8_t { unknown, free, occupied };

/// Where a loaded package's FPFH index came from.
enum class IndexSource : std::uint8_t {
  none,      ///< not loaded (LoadOptions) or no valid descriptor
  restored,  ///< from the package's fpfh_index section
  built,     ///< built at load (no stored index, or the loader asked for another config)
};

class MapPackage {
 public:
  /// Maps and checks the file; throws PackageError (or io::ReadError when it cannot be
  /// opened) naming the problem.
  explicit MapPackage(const std::filesystem::path& path, const LoadOptions& options = {});
  ~MapPackage();
  MapPackage(MapPackage&&) noexcept;
  MapPackage& operator=(MapPackage&&) noexcept;
  MapPackage(const MapPackage&) = delete;
  MapPackage& operator=(const MapPackage&) = delete;

  const std::filesystem::path& path() const;
  std::uint32_t format_version() const;
  /// CRC-32C of the whole file before its footer, as 8 hex digits: the map's version.
  std::uint32_t version_id() const;
  std::string version_hex() const;
  std::uint64_t file_size() const;

  const geo::Crs& crs() const;
  const Eigen::Vector3d& origin() const;
  std::size_t size() const;  ///< number of points

  std::span<const Eigen::Vector3f> points() const;
  std::span<const Eigen::Vector3f> normals() const;
  /// FPFH descriptors, 33 x size(), one column a point, straight from the mapping.
  Eigen::Map<const registration::Features> features() const;
  std::span<const Eigen::Vector3f> viewpoints() const;
  std::span<const std::byte> occupancy_blob() const;

  /// Occupancy of the octree leaf holding `map_point` (map frame); unknown when the
  /// package has no occupancy or it was not loaded.
  Occupancy occupancy_at(const Eigen::Vector3f& map_point) const;
  bool has_occupancy() const;
  double occupancy_resolution() const;  ///< m, 0 without occupancy

  const std::vector<Zone>& zones() const;
  /// The zone called `name`, or nullptr.
  const Zone* zone(std::string_view name) const;

  /// The 3-D index over points(); throws std::logic_error when not built.
  const registration::PointIndex& point_index() const;
  /// The FPFH index over features() (valid descriptors only, see FeatureIndex); throws
  /// std::logic_error when not built.
  const registration::FeatureIndex& feature_index() const;
  IndexSource feature_index_source() const;
  /// 1 where the descriptor is valid (not all zero), per point.
  const std::vector<std::uint8_t>& feature_valid() const;

  const std::string& header_json() const;  ///< the JSON header, as stored
  const std::vector<SectionInfo>& sections() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One checksum of a package, for `adit-map inspect --verify`.
struct ChecksumCheck {
  std::string what;  ///< "header", "section table", "JSON header", "section points", "file"
  std::uint32_t stored = 0;
  std::uint32_t computed = 0;
  bool ok() const { return stored == computed; }
};

/// Recomputes every checksum of the file without stopping at the first mismatch. Throws
/// PackageError only when the file's structure cannot be followed (bad magic, version,
/// sizes or offsets).
std::vector<ChecksumCheck> verify_package(const std::filesystem::path& path);

}  // namespace adit::map
