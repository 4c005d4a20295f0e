# Warning, sanitizer and include conventions shared by every Adit target.

# The sanitizer build (ADIT_SANITIZE=ON) instruments only the targets that parse
# untrusted input: the I/O layer, the control-point CSV (geo), the server and their tests
# (ADIT_SANITIZED_TARGETS).
# Everything else is built as usual and links the sanitizer runtime through adit_io.
set(ADIT_SANITIZED_TARGETS adit_io adit_geo adit_server adit-server test_io test_server adit-map
    CACHE STRING "Targets instrumented by the sanitizer build")

function(adit_target_defaults target)
  # -Wshadow=local is gcc's (the fuzz build uses clang).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                                           $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
                                           -Wnon-virtual-dtor)
  if(ADIT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(ADIT_SANITIZE AND (target IN_LIST ADIT_SANITIZED_TARGETS OR target MATCHES "^replay_"))
    # Not vptr: it probes memory through a pipe, which fails once descriptors run out (the
    # server's EMFILE test), and flags Boost.System's error categories falsely then.
    target_compile_options(${target} PRIVATE -g -fsanitize=address,undefined -fno-sanitize=vptr
                                             -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    # g++ 12 with -fsanitize=address warns falsely inside libstdc++'s <regex> (std::function
    # "may be used uninitialized"); the release build keeps the warning.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "STATIC_LIBRARY")
      target_link_options(${target} INTERFACE -fsanitize=address,undefined)
    else()
      target_link_options(${target} PRIVATE -fsanitize=address,undefined)
    endif()
  endif()
endfunction()

# adit_component(NAME [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# A static library `adit_NAME` from src/NAME/*.cpp.
function(adit_component name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp")
  add_library(adit_${name} STATIC ${sources})
  target_include_directories(adit_${name} PUBLIC "${PROJECT_SOURCE_DIR}/include"
                                          PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/${name}")
  target_link_libraries(adit_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  set_target_properties(adit_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  adit_target_defaults(adit_${name})
endfunction()

# adit_test_dir(NAME LIBS ... [FIXTURES F ...]): one GoogleTest binary `test_NAME` from
# tests/NAME/test_*.cpp; its tests require the named CTest fixtures.
function(adit_test_dir name)
  cmake_parse_arguments(ARG "" "" "FIXTURES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE ${ARG_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main
                                             GTest::gmock)
  target_compile_definitions(test_${name} PRIVATE
    ADIT_SHARED_DATA="${ADIT_SHARED_DATA}"
    ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ADIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  adit_target_defaults(test_${name})
  set(properties LABELS ${name})
  if(ARG_FIXTURES)
    list(APPEND properties FIXTURES_REQUIRED "${ARG_FIXTURES}")
  endif()
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()
