find_package(GTest REQUIRED)
include(GoogleTest)

# One folder per module; each holds its own CMakeLists.txt.
file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS test_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    get_filename_component(name "${dir}" NAME)
    # The sanitizer build runs only the tests of the code it instruments (I/O, server, and
    # the fuzz targets' replays).
    if(NOT ADIT_SANITIZE OR name STREQUAL "io" OR name STREQUAL "server" OR name STREQUAL "fuzz")
      add_subdirectory("${dir}")
    endif()
  endif()
endforeach()
