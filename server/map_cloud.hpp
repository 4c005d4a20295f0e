#pragma once
// Point clouds for the web viewer as one small binary format (application/x-adit-cloud):
// float32 offsets for the GPU plus the double-precision origin they are relative to, so
// that grid coordinates of 1e6..1e7 m never pass through float32.
//
// Layout, little-endian, 40-byte header then the points:
//   bytes  0..7   magic "ADITPTS1"
//   bytes  8..11  uint32 count: number of points that follow
//   bytes 12..15  uint32 total: points in the source before decimation (saturated)
//   bytes 16..39  float64 origin[3]: absolute coordinates of offset (0,0,0), metres
//   bytes 40..    float32 xyz[count]: offsets from origin, metres (12 bytes a point)
// GET /v1/maps/{map}/cloud sends the map frame (origin = the package's origin, grid
// east, north, up); POST /v1/decode sends an uploaded scan in its own frame.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace adit::server {

inline constexpr std::string_view kCloudMagic = "ADITPTS1";
inline constexpr std::string_view kCloudMediaType = "application/x-adit-cloud";
inline constexpr std::size_t kCloudHeaderBytes = 40;

/// Decimation limits of a cloud request.
struct CloudLimits {
  std::size_t default_points = 300000;  ///< points sent when the request names no max_points
  std::size_t max_points = 2000000;     ///< the largest max_points a request may ask for
};

/// A map's points as the viewer sees them; `owner` keeps the memory behind `points`
/// alive (the loaded map package).
struct MapPoints {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< grid E, N, H of the map frame's 0,0,0
  std::span<const Eigen::Vector3f> points;           ///< map frame, metres
  std::shared_ptr<const void> owner;
};

/// Indices kept when `total` points are thinned to at most `max_points`: evenly spaced,
/// first point included, deterministic. Returns the number kept.
std::size_t decimated_count(std::size_t total, std::size_t max_points);

/// The binary cloud of at most `max_points` of `points` (evenly spaced), with `origin`.
/// Throws std::invalid_argument when max_points is 0.
std::string encode_cloud(const Eigen::Vector3d& origin, std::span<const Eigen::Vector3f> points,
                         std::size_t max_points);

/// What decode_cloud() read back (tests, tools).
struct DecodedCloud {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::uint32_t total = 0;
  std::vector<Eigen::Vector3f> points;
};

/// Parses the binary cloud; throws std::invalid_argument naming the problem (bad magic,
/// truncated, size disagreeing with the count).
DecodedCloud decode_cloud(std::string_view bytes);

}  // namespace adit::server
