# adit-server with a real map package and the real Localizer, through the real binary:
# a package built here from a synthetic tunnel junction, scans in every upload format; and
# the real Jinchuan mine packed by adit-map, with pieces of a real recording.
adit_test_dir(server_maps adit_map adit_server)
set(server_tests "${CMAKE_CURRENT_SOURCE_DIR}/../server")
target_sources(test_server_maps PRIVATE
  "${server_tests}/http_client.cpp" "${server_tests}/schema_check.cpp"
  "${server_tests}/server_process.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/../common/run_command.cpp")
target_include_directories(test_server_maps PRIVATE "${server_tests}"
                                                    "${CMAKE_CURRENT_SOURCE_DIR}/../common")
add_dependencies(test_server_maps adit-server adit-map)
