# Issue 28's simulator sweep: map variants of a simulated scenario (thinned to another
# spacing, bent as a SLAM map without loop closure bends) with the truths that go with them,
# driven by run_sweep.py.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(adit-bench-map-variant map_variant.cpp)
target_link_libraries(adit-bench-map-variant PRIVATE adit CLI11::CLI11 nlohmann_json::nlohmann_json)
adit_target_defaults(adit-bench-map-variant)
