# adit-bench-localize: localizes a simulated scenario's sections against one map package
# and writes per-section accuracy, verdict, per-stage time and memory as JSON (bench/run).
if(TARGET adit_localize AND TARGET adit_map)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json 3.11 REQUIRED)
  add_executable(adit-bench-localize main.cpp)
  target_link_libraries(adit-bench-localize PRIVATE adit CLI11::CLI11 nlohmann_json::nlohmann_json)
  adit_target_defaults(adit-bench-localize)
endif()
