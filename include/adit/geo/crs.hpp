#pragma once
// Coordinate reference systems: transverse Mercator grids (UTM zones pinned by the
// user, national grids such as EPSG:5186, custom TM) on top of GeographicLib.
//
// Grid coordinates are (easting, northing, ellipsoidal height) in metres; geographic
// coordinates are latitude and longitude in degrees and ellipsoidal height in metres.
// A UTM zone is always the caller's choice: nothing here picks a zone from the data.
//
// Spellings accepted by Crs::parse:
//   EPSG:5186 (and the other codes of named_grids()), EPSG:326NN / EPSG:327NN,
//   utm:NNN / utm:NNS (e.g. utm:52N, utm:59s),
//   tm:lat0=38,lon0=127,k=1,x0=200000,y0=600000,ellps=GRS80  (ellps GRS80|WGS84|airy)

#include <Eigen/Core>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace adit::geo {

/// A CRS spelling or parameter that cannot be used; what() names the problem.
class CrsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class Ellipsoid { grs80, wgs84, airy };

std::string_view ellipsoid_name(Ellipsoid e);

/// Transverse Mercator parameters, in EPSG's terms.
struct TmParams {
  double lat0_deg = 0.0;        ///< latitude of natural origin, degrees
  double lon0_deg = 0.0;        ///< longitude of natural origin (central meridian), degrees
  double k0 = 1.0;              ///< scale factor on the central meridian
  double false_easting = 0.0;   ///< m
  double false_northing = 0.0;  ///< m
  Ellipsoid ellipsoid = Ellipsoid::grs80;
};

/// Latitude, longitude (degrees) and ellipsoidal height (m).
struct Geographic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height = 0.0;
};

/// A named grid of the built-in table (see named_grids()).
struct NamedGrid {
  int epsg = 0;
  std::string_view name;
  TmParams params;
};

/// The built-in table of named transverse Mercator grids, each checked against cs2cs.
std::span<const NamedGrid> named_grids();

class Crs {
 public:
  /// Parses one of the spellings above; throws CrsError naming the problem.
  static Crs parse(std::string_view spec);
  /// UTM zone 1..60 on WGS 84.
  static Crs utm(int zone, bool north);
  /// A custom transverse Mercator grid.
  static Crs transverse_mercator(const TmParams& params);

  /// Human-readable name, e.g. "Korea 2000 / Central Belt 2010" or "WGS 84 / UTM zone 52N".
  const std::string& name() const { return name_; }
  /// Canonical spelling that parse() accepts again: "EPSG:5186", "EPSG:32652", "tm:...".
  const std::string& code() const { return code_; }
  /// EPSG code, 0 for a custom grid.
  int epsg() const { return epsg_; }
  const TmParams& params() const { return params_; }
  /// Semi-major axis and flattening of the ellipsoid.
  double semi_major_axis() const;
  double flattening() const;

  Eigen::Vector3d to_grid(const Geographic& g) const;
  Geographic to_geographic(const Eigen::Vector3d& grid) const;

  /// Meridian convergence at a grid point: the bearing of grid north clockwise from
  /// true north, degrees. True heading = grid heading + convergence.
  double convergence_deg(const Eigen::Vector3d& grid) const;
  /// Point scale of the projection at a grid point (grid distance / ellipsoid distance).
  double point_scale(const Eigen::Vector3d& grid) const;
  /// Elevation factor R / (R + h) with R the Gaussian mean radius at the point's latitude.
  double elevation_factor(const Eigen::Vector3d& grid) const;
  /// Grid distance / ground distance at a point: point_scale * elevation_factor.
  double combined_scale_factor(const Eigen::Vector3d& grid) const;

  bool operator==(const Crs& other) const { return code_ == other.code_; }

 private:
  struct Projection;
  Crs(std::string name, std::string code, int epsg, const TmParams& params);
  void forward(const Geographic& g, double& x, double& y, double& gamma, double& k) const;
  void reverse(const Eigen::Vector3d& grid, Geographic& g, double& gamma, double& k) const;

  std::string name_;
  std::string code_;
  int epsg_ = 0;
  TmParams params_;
  std::shared_ptr<const Projection> projection_;  ///< immutable, shared between copies
};

}  // namespace adit::geo
