# bench_quick: the benchmark harness's smoke test (bench/run --quick). It simulates one
# small scenario, packs it, localizes three sections with this build's binaries (it never
# rebuilds) and one Open3D query, and checks that the results are well formed: schema
# keys present, numbers finite, every section accounted for. No timing or accuracy asserts.
if(TARGET adit-bench-localize AND TARGET adit-map)
  add_test(NAME bench_quick
           COMMAND ${PROJECT_SOURCE_DIR}/bench/run --quick --build-dir ${PROJECT_BINARY_DIR})
  set_tests_properties(bench_quick PROPERTIES TIMEOUT 900 LABELS bench)
endif()

# soak_smoke: bench/server/soak.py for half a minute on the packed demo map: valid and hostile
# requests from 8 clients; fails on a crash, a failed valid request, a malformed request not
# answered 4xx, a 5xx, or descriptors left open. The 20-minute soak is the benchmark.
if(TARGET adit-server)
  add_test(NAME soak_smoke
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/server/soak.py --smoke
                   --minutes 0.5 --server $<TARGET_FILE:adit-server>
                   --map ${PROJECT_BINARY_DIR}/testdata/demo_manifest/demo.adm
                   --demo ${PROJECT_SOURCE_DIR}/maps/demo
                   --out ${CMAKE_CURRENT_BINARY_DIR}/soak_smoke.json)
  set_tests_properties(soak_smoke PROPERTIES FIXTURES_REQUIRED demo_manifest_map TIMEOUT 600
                       LABELS "bench;server")
endif()
