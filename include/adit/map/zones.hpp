#pragma once
// Named zones (levels, areas) of a map: a polygon in grid coordinates (easting,
// northing) with a height range, used by the server to restrict the search (priors).
//
// Files (parse_zones detects the kind from the first non-blank character):
//   GeoJSON: a FeatureCollection (or one Feature) of Polygon geometries in grid
//            coordinates, properties "name" (required, unique), "zmin" and "zmax"
//            (optional, m; missing = unbounded). The first ring is the outline, further
//            rings are holes.
//   CSV:     `name,E,N,zmin,zmax`, one polygon vertex a line, vertices of a zone on
//            consecutive lines in order; zmin/zmax repeat on each line (empty =
//            unbounded). A header line is optional; '#' lines are comments.

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace adit::map {

class ZoneError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Zone {
  std::string name;
  std::vector<Eigen::Vector2d> outline;             ///< grid E, N; not closed (last != first)
  std::vector<std::vector<Eigen::Vector2d>> holes;  ///< grid E, N
  double zmin = -std::numeric_limits<double>::infinity();  ///< m, grid height
  double zmax = std::numeric_limits<double>::infinity();   ///< m, grid height
};

/// True when `grid` (E, N, H) lies inside the outline, outside every hole, and
/// zmin <= H <= zmax. Points on an edge may fall either way.
bool contains(const Zone& zone, const Eigen::Vector3d& grid);

/// Parses zone GeoJSON or CSV text; `name` appears in error messages. Checks that each
/// zone has a name (unique), >= 3 distinct vertices, finite coordinates, zmin <= zmax.
std::vector<Zone> parse_zones(std::string_view text, const std::string& name);

/// Validates zones built in code with the same rules; throws ZoneError.
void validate_zones(const std::vector<Zone>& zones);

}  // namespace adit::map
