# bench_slam: odometry accuracy (ATE, relative translation error over 10 m / 100 m) with and
# without IMU, degeneracy on the straight drift, and frames per second, on simulated mines.
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(bench_slam main.cpp)
target_link_libraries(bench_slam PRIVATE adit_slam adit_sim nlohmann_json::nlohmann_json)
adit_target_defaults(bench_slam)
