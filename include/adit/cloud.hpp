#pragma once
// A point cloud with a double-precision origin and float32 offsets from it.
//
// Absolute coordinates (grid eastings and northings of 1e5..1e7 m) never pass
// through float32: `origin` holds them in double, `points` hold offsets of at
// most a few kilometres, where float32 keeps sub-millimetre steps.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace adit {

/// Coordinate reference system as carried by a file (LAS WKT/GeoTIFF, ...).
struct CrsTag {
  std::string wkt;  ///< OGC WKT, empty when the file has none
  int epsg = 0;     ///< EPSG code when known (GeoTIFF key or WKT authority), else 0
  bool empty() const { return wkt.empty() && epsg == 0; }
};

/// What a simulated or classified point is (LAS classification codes where they exist).
enum class PointLabel : std::uint8_t {
  unclassified = 1,
  ground = 2,
  rock = 6,  // LAS "building"; rock surface of a drift
  noise = 7,
  infrastructure = 19,  // pipes, ducts, rails, bolts, doors, parked equipment
  dust = 20,            // mist and dust outliers
  moving = 21,          // people, vehicles
};

struct PointCloud {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< absolute coordinates of offset (0,0,0), m
  std::vector<Eigen::Vector3f> points;               ///< offsets from origin, m

  // Optional per-point attributes: each is either empty or of points.size().
  std::vector<float> intensity;              ///< sensor units
  std::vector<double> time;                  ///< seconds (absolute or within a sweep)
  std::vector<std::uint16_t> ring;           ///< laser/beam index
  std::vector<std::uint8_t> classification;  ///< PointLabel or LAS class

  CrsTag crs;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  Eigen::Vector3d absolute(std::size_t i) const { return origin + points[i].cast<double>(); }
  bool has_intensity() const { return !intensity.empty(); }
  bool has_time() const { return !time.empty(); }
  bool has_ring() const { return !ring.empty(); }
  bool has_classification() const { return !classification.empty(); }
};

/// Axis-aligned bounds in absolute (double) coordinates.
struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  bool valid() const { return (min.array() <= max.array()).all(); }
};

Bounds bounds(const PointCloud& cloud);

/// Throws std::invalid_argument when an attribute vector's size disagrees with the points.
void check_consistent(const PointCloud& cloud);

/// Moves the origin (e.g. to a map package's origin) keeping absolute coordinates;
/// offsets are recomputed in double and rounded once to float.
void set_origin(PointCloud& cloud, const Eigen::Vector3d& new_origin);

}  // namespace adit
