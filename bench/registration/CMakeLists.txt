# bench_registration: per-stage times of the global registration pipeline on fixed inputs
# (the synthetic drift of tests/registration and the small_gicp pair), JSON out.
add_executable(bench_registration main.cpp)
target_link_libraries(bench_registration PRIVATE adit_registration adit_io)
target_include_directories(bench_registration PRIVATE "${PROJECT_SOURCE_DIR}/tests/registration")
target_compile_definitions(bench_registration PRIVATE ADIT_SHARED_DATA="${ADIT_SHARED_DATA}")
adit_target_defaults(bench_registration)
