# Integration tests through the real adit-map (and adit-server) binaries.
find_package(nlohmann_json 3.11 REQUIRED)
adit_test_dir(cli adit_io)
target_sources(test_cli PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../common/run_command.cpp")
target_include_directories(test_cli PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../common")
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_cli adit-map adit-server)
