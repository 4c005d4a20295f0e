# Coordinate reference systems and georeferencing. Debian's GeographicLib ships only a
# find module without an imported target, so make one here.
if(NOT TARGET GeographicLib::GeographicLib)
  find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
  find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/TransverseMercator.hpp REQUIRED)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${GEOGRAPHICLIB_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${GEOGRAPHICLIB_INCLUDE_DIR}")
endif()
adit_component(geo PUBLIC_LIBS adit_io Eigen3::Eigen PRIVATE_LIBS GeographicLib::GeographicLib)
