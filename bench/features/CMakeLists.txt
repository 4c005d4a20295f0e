# bench_features: times downsampling, normals, FPFH and feature matching on fixed seeded
# synthetic drifts; writes JSON to the path given as its only argument.
find_package(nlohmann_json 3 REQUIRED)
add_executable(bench_features ${CMAKE_CURRENT_LIST_DIR}/main.cpp)
target_link_libraries(bench_features PRIVATE adit_registration nlohmann_json::nlohmann_json)
adit_target_defaults(bench_features)
