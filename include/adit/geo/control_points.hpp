#pragma once
// Ground control points: a point's coordinates in the mapping frame (SLAM metres) and
// its surveyed grid coordinates (easting, northing, height of the CRS).
//
// CSV text: `id,x,y,z,E,N,H[,check]`, one point a line; the header line is optional
// (when present, columns are found by name, case-insensitive, and may come in any
// order); ids are strings; `check` is 1/true/yes/check for a held-out check point;
// blank lines and lines starting with '#' are skipped.

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace adit::geo {

/// Control points that cannot be used (malformed CSV, too few, collinear, wrong units,
/// swapped axes, duplicate ids); what() names the problem.
class GeorefError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ControlPoint {
  std::string id;
  Eigen::Vector3d map = Eigen::Vector3d::Zero();   ///< mapping frame x, y, z, m
  Eigen::Vector3d grid = Eigen::Vector3d::Zero();  ///< grid E, N, H, m
  bool check = false;                              ///< held out of the fit, only checked against it
};

/// Parses control point CSV text; `name` (a file name) appears in error messages.
/// Duplicate ids are refused here.
std::vector<ControlPoint> parse_control_points(std::string_view text, const std::string& name);

}  // namespace adit::geo
