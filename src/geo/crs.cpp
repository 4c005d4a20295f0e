#include "adit/geo/crs.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>

namespace adit::geo {

namespace {

constexpr double kUtmK0 = 0.9996;

// Every entry was compared with `projinfo EPSG:NNNN -o PROJ` and is checked against
// cs2cs in tests/data/crs_reference.csv.
constexpr std::array kNamedGrids{
    NamedGrid{5185,
              "Korea 2000 / West Belt 2010",
              {38.0, 125.0, 1.0, 200000.0, 600000.0, Ellipsoid::grs80}},
    NamedGrid{5186,
              "Korea 2000 / Central Belt 2010",
              {38.0, 127.0, 1.0, 200000.0, 600000.0, Ellipsoid::grs80}},
    NamedGrid{5187,
              "Korea 2000 / East Belt 2010",
              {38.0, 129.0, 1.0, 200000.0, 600000.0, Ellipsoid::grs80}},
    NamedGrid{5188,
              "Korea 2000 / East Sea Belt 2010",
              {38.0, 131.0, 1.0, 200000.0, 600000.0, Ellipsoid::grs80}},
    NamedGrid{5181,
              "Korea 2000 / Central Belt",
              {38.0, 127.0, 1.0, 200000.0, 500000.0, Ellipsoid::grs80}},
    NamedGrid{2193,
              "NZGD2000 / New Zealand Transverse Mercator 2000",
              {0.0, 173.0, 0.9996, 1600000.0, 10000000.0, Ellipsoid::grs80}},
    NamedGrid{27700,
              "OSGB36 / British National Grid",
              {49.0, -2.0, 0.9996012717, 400000.0, -100000.0, Ellipsoid::airy}},
};

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

int parse_int(std::string_view s, std::string_view spec) {
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size())
    throw CrsError("CRS '" + std::string(spec) + "': '" + std::string(s) + "' is not a number");
  return v;
}

double parse_double(std::string_view s, std::string_view key, std::string_view spec) {
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw CrsError("CRS '" + std::string(spec) + "': " + std::string(key) + "='" + std::string(s) +
                   "' is not a number");
  return v;
}

Crs parse_tm(std::string_view body, std::string_view spec) {
  std::map<std::string, std::string> kv;
  std::size_t pos = 0;
  while (pos <= body.size()) {
    const std::size_t end = std::min(body.find(',', pos), body.size());
    const std::string_view item = body.substr(pos, end - pos);
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos)
      throw CrsError("CRS '" + std::string(spec) + "': expected key=value, got '" +
                     std::string(item) + "'");
    const std::string key = lower(item.substr(0, eq));
    if (!kv.emplace(key, std::string(item.substr(eq + 1))).second)
      throw CrsError("CRS '" + std::string(spec) + "': " + key + " given twice");
    pos = end + 1;
  }
  static constexpr std::array<std::string_view, 6> kKeys{"lat0", "lon0", "k", "x0", "y0", "ellps"};
  for (const auto& [key, value] : kv) {
    if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end())
      throw CrsError("CRS '" + std::string(spec) + "': unknown key '" + key +
                     "' (expected lat0, lon0, k, x0, y0, ellps)");
  }
  for (const auto key : {"lat0", "lon0", "k", "x0", "y0"}) {
    if (!kv.count(key))
      throw CrsError("CRS '" + std::string(spec) + "': missing " + key +
                     " (tm:lat0=..,lon0=..,k=..,x0=..,y0=..,ellps=GRS80|WGS84)");
  }
  TmParams p;
  p.lat0_deg = parse_double(kv["lat0"], "lat0", spec);
  p.lon0_deg = parse_double(kv["lon0"], "lon0", spec);
  p.k0 = parse_double(kv["k"], "k", spec);
  p.false_easting = parse_double(kv["x0"], "x0", spec);
  p.false_northing = parse_double(kv["y0"], "y0", spec);
  const std::string ellps = kv.count("ellps") ? lower(kv["ellps"]) : "grs80";
  if (ellps == "grs80") {
    p.ellipsoid = Ellipsoid::grs80;
  } else if (ellps == "wgs84") {
    p.ellipsoid = Ellipsoid::wgs84;
  } else if (ellps == "airy") {
    p.ellipsoid = Ellipsoid::airy;
  } else {
    throw CrsError("CRS '" + std::string(spec) + "': unknown ellipsoid '" + kv["ellps"] +
                   "' (GRS80, WGS84 or airy)");
  }
  return Crs::transverse_mercator(p);
}

}  // namespace

std::string_view ellipsoid_name(Ellipsoid e) {
  switch (e) {
    case Ellipsoid::grs80:
      return "GRS80";
    case Ellipsoid::wgs84:
      return "WGS84";
    case Ellipsoid::airy:
      return "airy";
  }
  return "?";
}

std::span<const NamedGrid> named_grids() {
  return kNamedGrids;
}

struct Crs::Projection {
  GeographicLib::TransverseMercator tm;
  double northing_of_origin;  ///< TM northing of (lat0, lon0) before the false northing
  Projection(double a, double f, const TmParams& p) : tm(a, f, p.k0), northing_of_origin(0.0) {
    double x = 0.0;
    tm.Forward(p.lon0_deg, p.lat0_deg, p.lon0_deg, x, northing_of_origin);
  }
};

namespace {
void ellipsoid_axes(Ellipsoid e, double& a, double& f) {
  switch (e) {
    case Ellipsoid::grs80:
      a = 6378137.0;
      f = 1.0 / 298.257222101;
      return;
    case Ellipsoid::wgs84:
      a = GeographicLib::Constants::WGS84_a();
      f = GeographicLib::Constants::WGS84_f();
      return;
    case Ellipsoid::airy:
      a = 6377563.396;
      f = 1.0 / 299.3249646;
      return;
  }
}
}  // namespace

Crs::Crs(std::string name, std::string code, int epsg, const TmParams& params)
    : name_(std::move(name)), code_(std::move(code)), epsg_(epsg), params_(params) {
  if (!(params.k0 > 0.1 && params.k0 < 10.0))
    throw CrsError("CRS " + code_ + ": scale factor k=" + shortest(params.k0) + " is implausible");
  if (!(std::abs(params.lat0_deg) < 90.0))
    throw CrsError("CRS " + code_ + ": lat0 must lie in (-90, 90)");
  if (!(std::abs(params.lon0_deg) <= 180.0))
    throw CrsError("CRS " + code_ + ": lon0 must lie in [-180, 180]");
  double a = 0.0, f = 0.0;
  ellipsoid_axes(params.ellipsoid, a, f);
  projection_ = std::make_shared<const Projection>(a, f, params);
}

Crs Crs::utm(int zone, bool north) {
  if (zone < 1 || zone > 60)
    throw CrsError("UTM zone " + std::to_string(zone) + " does not exist (1..60)");
  TmParams p;
  p.lon0_deg = -183.0 + 6.0 * zone;
  p.k0 = kUtmK0;
  p.false_easting = 500000.0;
  p.false_northing = north ? 0.0 : 10000000.0;
  p.ellipsoid = Ellipsoid::wgs84;
  const int epsg = (north ? 32600 : 32700) + zone;
  return Crs("WGS 84 / UTM zone " + std::to_string(zone) + (north ? "N" : "S"),
             "EPSG:" + std::to_string(epsg), epsg, p);
}

Crs Crs::transverse_mercator(const TmParams& p) {
  const std::string code = "tm:lat0=" + shortest(p.lat0_deg) + ",lon0=" + shortest(p.lon0_deg) +
                           ",k=" + shortest(p.k0) + ",x0=" + shortest(p.false_easting) +
                           ",y0=" + shortest(p.false_northing) +
                           ",ellps=" + std::string(ellipsoid_name(p.ellipsoid));
  return Crs("Transverse Mercator (" + code.substr(3) + ")", code, 0, p);
}

Crs Crs::parse(std::string_view spec) {
  const std::string s = lower(spec);
  if (s.rfind("epsg:", 0) == 0) {
    const int code = parse_int(std::string_view(s).substr(5), spec);
    if (code > 32600 && code <= 32660) return utm(code - 32600, true);
    if (code > 32700 && code <= 32760) return utm(code - 32700, false);
    for (const auto& g : kNamedGrids) {
      if (g.epsg == code)
        return Crs(std::string(g.name), "EPSG:" + std::to_string(code), code, g.params);
    }
    throw CrsError("CRS 'EPSG:" + std::to_string(code) +
                   "' is not in Adit's table (UTM EPSG:326NN/327NN, 5181, 5185-5188, 2193, "
                   "27700); give it as tm:lat0=..,lon0=..,k=..,x0=..,y0=..,ellps=..");
  }
  if (s.rfind("utm:", 0) == 0) {
    std::string_view body = std::string_view(s).substr(4);
    if (body.empty() || (body.back() != 'n' && body.back() != 's'))
      throw CrsError("CRS '" + std::string(spec) +
                     "': give the zone with its hemisphere, e.g. utm:52N or utm:59S");
    const bool north = body.back() == 'n';
    body.remove_suffix(1);
    return utm(parse_int(body, spec), north);
  }
  if (s.rfind("tm:", 0) == 0) return parse_tm(std::string_view(spec).substr(3), spec);
  throw CrsError("CRS '" + std::string(spec) +
                 "' not understood: use EPSG:5186, EPSG:326NN/327NN, utm:52N or "
                 "tm:lat0=..,lon0=..,k=..,x0=..,y0=..,ellps=GRS80|WGS84");
}

double Crs::semi_major_axis() const {
  return projection_->tm.EquatorialRadius();
}
double Crs::flattening() const {
  return projection_->tm.Flattening();
}

void Crs::forward(const Geographic& g, double& x, double& y, double& gamma, double& k) const {
  if (!(std::abs(g.lat_deg) <= 90.0) || !std::isfinite(g.lon_deg))
    throw CrsError("latitude/longitude out of range");
  projection_->tm.Forward(params_.lon0_deg, g.lat_deg, g.lon_deg, x, y, gamma, k);
  x += params_.false_easting;
  y += params_.false_northing - projection_->northing_of_origin;
}

void Crs::reverse(const Eigen::Vector3d& grid, Geographic& g, double& gamma, double& k) const {
  if (!grid.allFinite()) throw CrsError("grid coordinates are not finite");
  const double x = grid.x() - params_.false_easting;
  const double y = grid.y() - params_.false_northing + projection_->northing_of_origin;
  projection_->tm.Reverse(params_.lon0_deg, x, y, g.lat_deg, g.lon_deg, gamma, k);
  g.height = grid.z();
}

Eigen::Vector3d Crs::to_grid(const Geographic& g) const {
  double x = 0.0, y = 0.0, gamma = 0.0, k = 0.0;
  forward(g, x, y, gamma, k);
  return {x, y, g.height};
}

Geographic Crs::to_geographic(const Eigen::Vector3d& grid) const {
  Geographic g;
  double gamma = 0.0, k = 0.0;
  reverse(grid, g, gamma, k);
  return g;
}

double Crs::convergence_deg(const Eigen::Vector3d& grid) const {
  Geographic g;
  double gamma = 0.0, k = 0.0;
  reverse(grid, g, gamma, k);
  return gamma;
}

double Crs::point_scale(const Eigen::Vector3d& grid) const {
  Geographic g;
  double gamma = 0.0, k = 0.0;
  reverse(grid, g, gamma, k);
  return k;
}

double Crs::elevation_factor(const Eigen::Vector3d& grid) const {
  const Geographic g = to_geographic(grid);
  const double a = semi_major_axis();
  const double f = flattening();
  const double e2 = f * (2.0 - f);
  const double s = std::sin(g.lat_deg * M_PI / 180.0);
  const double w = 1.0 - e2 * s * s;
  const double n = a / std::sqrt(w);                     // prime vertical radius
  const double m = a * (1.0 - e2) / (w * std::sqrt(w));  // meridian radius
  const double r = std::sqrt(m * n);                     // Gaussian mean radius
  return r / (r + g.height);
}

double Crs::combined_scale_factor(const Eigen::Vector3d& grid) const {
  return point_scale(grid) * elevation_factor(grid);
}

}  // namespace adit::geo
