#include "adit/geo/wkt.hpp"

#include <charconv>

namespace adit::geo {

namespace {

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

struct Datum {
  const char* geogcs;
  const char* datum;
  const char* spheroid;
  int geog_epsg;
};

Datum datum_of(const Crs& crs) {
  switch (crs.params().ellipsoid) {
    case Ellipsoid::wgs84:
      return {"WGS 84", "WGS_1984", "WGS 84", 4326};
    case Ellipsoid::airy:
      return {"OSGB 1936", "OSGB_1936", "Airy 1830", 4277};
    case Ellipsoid::grs80:
      break;
  }
  if (crs.epsg() >= 5181 && crs.epsg() <= 5188)
    return {"Korea 2000", "Geocentric_datum_of_Korea", "GRS 1980", 4737};
  if (crs.epsg() == 2193) return {"NZGD2000", "New_Zealand_Geodetic_Datum_2000", "GRS 1980", 4167};
  return {"GRS 1980 ellipsoid", "unknown_GRS80", "GRS 1980", 0};
}

}  // namespace

std::string to_wkt(const Crs& crs) {
  const auto& p = crs.params();
  const Datum d = datum_of(crs);
  const bool known = crs.epsg() != 0;
  std::string w = "PROJCS[\"" + crs.name() + "\",GEOGCS[\"" + d.geogcs + "\",DATUM[\"" + d.datum +
                  "\",SPHEROID[\"" + d.spheroid + "\"," + num(crs.semi_major_axis()) + "," +
                  num(1.0 / crs.flattening()) +
                  "]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\","
                  "0.0174532925199433]";
  if (known && d.geog_epsg) w += ",AUTHORITY[\"EPSG\",\"" + std::to_string(d.geog_epsg) + "\"]";
  w += "],PROJECTION[\"Transverse_Mercator\"],PARAMETER[\"latitude_of_origin\"," + num(p.lat0_deg) +
       "],PARAMETER[\"central_meridian\"," + num(p.lon0_deg) + "],PARAMETER[\"scale_factor\"," +
       num(p.k0) + "],PARAMETER[\"false_easting\"," + num(p.false_easting) +
       "],PARAMETER[\"false_northing\"," + num(p.false_northing) +
       "],UNIT[\"metre\",1],AXIS[\"Easting\",EAST],AXIS[\"Northing\",NORTH]";
  if (known) w += ",AUTHORITY[\"EPSG\",\"" + std::to_string(crs.epsg()) + "\"]";
  return w + "]";
}

}  // namespace adit::geo
