#pragma once
// Coordinate reference systems in LAS: OGC WKT records (LASF_Projection 2112) and
// GeoTIFF key directories (LASF_Projection 34735), read into and written from CrsTag.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "adit/cloud.hpp"

namespace adit::io::detail::las {

/// What the projection records of one file said; combine() turns it into a CrsTag.
struct CrsRecords {
  std::string wkt;
  int geotiff_epsg = 0;  ///< ProjectedCSTypeGeoKey, else GeographicTypeGeoKey

  /// Parses one LASF_Projection record; other record ids are ignored. A malformed
  /// GeoKey directory is refused through `name` (the file) in the message.
  void add(std::uint16_t record_id, std::span<const std::byte> payload, const std::string& name);

  /// WKT-first when the header's WKT bit is set, GeoTIFF-first otherwise.
  CrsTag combine(bool wkt_flag) const;
};

/// The EPSG code of a WKT's last AUTHORITY["EPSG","N"] (WKT1) or ID["EPSG",N] (WKT2); 0 if none.
int epsg_from_wkt(std::string_view wkt);

/// A GeoKeyDirectoryTag (as uint16 values) stating `epsg` as the projected (or, for codes
/// 4000-4999, geographic) CRS in metres.
std::vector<std::uint16_t> geokey_directory(int epsg);

}  // namespace adit::io::detail::las
