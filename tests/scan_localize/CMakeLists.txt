# Raw simulated frames -> `adit localize --frames` (the SLAM front end in the client) ->
# adit-server on the demo map, through the real binaries; the simulator's own accumulated
# cloud of the same section beside it. The demo mine is simulated once with raw frames for
# one section (the committed demo has none) and its map packed once.
set(fixture "${PROJECT_BINARY_DIR}/testdata/scan_localize")
set(section vlp16_20m_03)
add_test(NAME fixture_scan_localize_simulate
         COMMAND adit-map simulate --preset demo --seed 1 --map-voxel 0.4 --local-voxel 0.25
                 --raw-frames ${section} --quiet --out "${fixture}/demo")
add_test(NAME fixture_scan_localize_pack
         COMMAND adit-map pack "${fixture}/demo/map/map_grid.las"
                 --trajectory "${fixture}/demo/map/trajectory_grid.tum" --crs EPSG:32652
                 -o "${fixture}/demo.adm")
set_tests_properties(fixture_scan_localize_simulate PROPERTIES
                     FIXTURES_SETUP scan_localize_sim TIMEOUT 900)
set_tests_properties(fixture_scan_localize_pack PROPERTIES FIXTURES_SETUP scan_localize_map
                     FIXTURES_REQUIRED scan_localize_sim TIMEOUT 600)
add_test(NAME scan_localize_frames_through_server
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_scan_localize.py"
                 --server $<TARGET_FILE:adit-server> --client $<TARGET_FILE:adit-client>
                 --map "${fixture}/demo.adm" --scenario "${fixture}/demo" --section ${section}
                 --out "${CMAKE_CURRENT_BINARY_DIR}/scan_localize_output")
set_tests_properties(scan_localize_frames_through_server PROPERTIES
                     FIXTURES_REQUIRED "scan_localize_map;scan_localize_sim" TIMEOUT 900
                     LABELS slam)
