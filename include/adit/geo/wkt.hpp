#pragma once
// OGC WKT 1 for a Crs, for files that record their CRS (LAS, the map package).

#include <string>

#include "adit/geo/crs.hpp"

namespace adit::geo {

/// PROJCS[...] with the ellipsoid, Transverse_Mercator parameters, metres, and the EPSG
/// authority when the CRS has a code.
std::string to_wkt(const Crs& crs);

}  // namespace adit::geo
