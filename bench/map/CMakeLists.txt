# Pack and load times of a map package (~1e5 downsampled points); writes JSON.
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(bench_map main.cpp)
target_link_libraries(bench_map PRIVATE adit_map adit_io nlohmann_json::nlohmann_json)
adit_target_defaults(bench_map)
