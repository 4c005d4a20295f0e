# Issue 6's acceptance through the real binaries (bench/demo_manifest/run_demo_manifest.py):
# every section of the committed demo manifest, uploaded by the real `adit` client in every
# supported format (binary and ASCII PCD, LAS 1.4, PLY, XYZ) to the real adit-server on the
# packed demo map, localizes within 0.1 m / 0.5 deg of the simulator's truth or comes back
# `ambiguous`; negatives come back not localized; a run where none localizes fails. The map
# is packed once, as scripts/demo.sh packs it. Every answer is checked against the server's
# OpenAPI document (check_response, with the server tests' schema validator).
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(check_response check_response.cpp "${PROJECT_SOURCE_DIR}/tests/server/schema_check.cpp")
target_include_directories(check_response PRIVATE "${PROJECT_SOURCE_DIR}/tests/server")
target_link_libraries(check_response PRIVATE nlohmann_json::nlohmann_json)
adit_target_defaults(check_response)
set(demo "${PROJECT_SOURCE_DIR}/maps/demo")
set(fixture "${PROJECT_BINARY_DIR}/testdata/demo_manifest")
file(MAKE_DIRECTORY "${fixture}")
add_test(NAME fixture_demo_manifest_pack
         COMMAND adit-map pack "${demo}/map/map_grid.las" --trajectory "${demo}/map/trajectory_grid.tum"
                 --crs EPSG:32652 -o "${fixture}/demo.adm")
set_tests_properties(fixture_demo_manifest_pack PROPERTIES FIXTURES_SETUP demo_manifest_map
                     TIMEOUT 600)
add_test(NAME demo_manifest_every_format_through_server
         COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/bench/demo_manifest/run_demo_manifest.py"
                 --server $<TARGET_FILE:adit-server> --client $<TARGET_FILE:adit-client>
                 --convert $<TARGET_FILE:convert_cloud> --map "${fixture}/demo.adm"
                 --check-response $<TARGET_FILE:check_response> --demo "${demo}"
                 --out "${CMAKE_CURRENT_BINARY_DIR}/demo_manifest_output")
set_tests_properties(demo_manifest_every_format_through_server PROPERTIES
                     FIXTURES_REQUIRED demo_manifest_map TIMEOUT 1200 LABELS server)
