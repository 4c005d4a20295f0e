# adit: the command-line client of adit-server. The target is adit-client (the name
# `adit` is the engine library); the executable is called adit.
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
add_executable(adit-client main.cpp http.cpp report.cpp upload.cpp cmd_scan.cpp)
set_target_properties(adit-client PROPERTIES OUTPUT_NAME adit)
target_link_libraries(adit-client PRIVATE Boost::headers CLI11::CLI11 nlohmann_json::nlohmann_json
                                          Threads::Threads)
target_link_libraries(adit-client PRIVATE adit_slam)  # adit scan (SLAM front end)
target_compile_definitions(adit-client PRIVATE BOOST_ASIO_NO_DEPRECATED)
adit_target_defaults(adit-client)
