# Server and client tests: the handler and its parts in process, and the real
# adit-server and adit binaries through real sockets.
find_package(Boost 1.74 REQUIRED)
adit_test_dir(server adit_server)
target_sources(test_server PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}/http_client.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/schema_check.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/server_process.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/../common/run_command.cpp")
target_include_directories(test_server PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../common")
add_dependencies(test_server adit-server adit-client)
