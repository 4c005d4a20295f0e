find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)

# One file per subcommand; commands that need engine components are compiled only
# when those components are built.
file(GLOB command_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp")
add_executable(adit-map main.cpp ${command_sources})
target_link_libraries(adit-map PRIVATE adit CLI11::CLI11 nlohmann_json::nlohmann_json)
adit_target_defaults(adit-map)
