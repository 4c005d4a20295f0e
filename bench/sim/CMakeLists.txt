# bench_sim: time to generate the demo mine with 20 local sections (writes JSON).
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE adit_sim nlohmann_json::nlohmann_json)
adit_target_defaults(bench_sim)
