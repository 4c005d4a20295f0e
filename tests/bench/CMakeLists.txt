# bench_quick: the benchmark harness's smoke test (bench/run --quick). It simulates one
# small scenario, packs it, localizes three sections with this build's binaries (it never
# rebuilds) and one Open3D query, and checks that the results are well formed: schema
# keys present, numbers finite, every section accounted for. No timing or accuracy asserts.
if(TARGET adit-bench-localize AND TARGET adit-map)
  add_test(NAME bench_quick
           COMMAND ${PROJECT_SOURCE_DIR}/bench/run --quick --build-dir ${PROJECT_BINARY_DIR})
  set_tests_properties(bench_quick PROPERTIES TIMEOUT 900 LABELS bench)
endif()
