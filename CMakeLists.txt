cmake_minimum_required(VERSION 3.22)
project(adit VERSION 0.1.0 LANGUAGES CXX)

option(ADIT_WERROR "Treat warnings as errors (on in CI)" OFF)
option(ADIT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ADIT_FUZZ "Also build the libFuzzer binaries of tests/fuzz (clang; bench/fuzz/run)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(AditTargets)

# Real scans shipped beside the project (see ../shared/data/real/README.md).
get_filename_component(ADIT_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/real" ABSOLUTE)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_path(LZF_INCLUDE_DIR lzf.h PATH_SUFFIXES liblzf REQUIRED)
find_library(LZF_LIBRARY lzf REQUIRED)
# Debian's GeographicLib ships only a find module without an imported target: make one.
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/TransverseMercator.hpp REQUIRED)
add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
set_target_properties(GeographicLib::GeographicLib PROPERTIES
  IMPORTED_LOCATION "${GEOGRAPHICLIB_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${GEOGRAPHICLIB_INCLUDE_DIR}")

add_subdirectory(src)
add_subdirectory(map_tools)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt")
  add_subdirectory(server)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/client/CMakeLists.txt" )
  add_subdirectory(client)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt" )
  add_subdirectory(bench)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
