# bench_mapping: a ~300 m simulated loop through adit::slam::Mapper (odometry, loop closure,
# pose graph): ATE and loop error before/after loop closure, wall time against acquisition.
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(bench_mapping main.cpp)
target_link_libraries(bench_mapping PRIVATE adit_slam adit_sim nlohmann_json::nlohmann_json)
target_include_directories(bench_mapping PRIVATE "${PROJECT_SOURCE_DIR}/tests/slam")
adit_target_defaults(bench_mapping)
