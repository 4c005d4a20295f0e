# Component `sim`: procedural mines, sensor models and scenario output (adit-map simulate).
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
  find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/TransverseMercator.hpp REQUIRED)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${GEOGRAPHICLIB_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${GEOGRAPHICLIB_INCLUDE_DIR}")
endif()
adit_component(sim PUBLIC_LIBS adit_io Eigen3::Eigen
               PRIVATE_LIBS embree nlohmann_json::nlohmann_json GeographicLib::GeographicLib
                            Threads::Threads)
