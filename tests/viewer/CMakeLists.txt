# The web viewer: its endpoints in process (GoogleTest, test_viewer) and the page itself
# end to end in headless Chromium against the real adit-server and the demo map
# (viewer_browser_e2e: Debian chromium + chromium-driver + python3-selenium).
adit_test_dir(viewer adit_server)
target_sources(test_viewer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../server/schema_check.cpp")
target_include_directories(test_viewer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../server")

# The demo map package with its georeferencing recorded: georef the mapping run from
# maps/demo's ground control points, then pack the result with the georef report (so the
# provenance page has residuals). Made once; the fixture names are the viewer's own.
set(demo "${PROJECT_SOURCE_DIR}/maps/demo")
set(fixture "${PROJECT_BINARY_DIR}/testdata/viewer")
file(MAKE_DIRECTORY "${fixture}")
add_test(NAME fixture_viewer_georef
         COMMAND adit-map georef "${demo}/map/map_mapping.las" --gcps "${demo}/gcp.csv"
                 --crs EPSG:32652 -o "${fixture}/georef.json" --apply "${fixture}/map_grid.las"
                 --trajectory "${demo}/map/trajectory_mapping.tum"
                 --trajectory-out "${fixture}/trajectory_grid.tum")
add_test(NAME fixture_viewer_pack
         COMMAND adit-map pack "${fixture}/map_grid.las" --trajectory "${fixture}/trajectory_grid.tum"
                 --crs EPSG:32652 --georef-report "${fixture}/georef.json" -o "${fixture}/demo.adm")
set_tests_properties(fixture_viewer_georef PROPERTIES FIXTURES_SETUP viewer_demo_georef TIMEOUT 300)
set_tests_properties(fixture_viewer_pack PROPERTIES FIXTURES_SETUP viewer_demo_map
                     FIXTURES_REQUIRED viewer_demo_georef TIMEOUT 600)

add_test(NAME viewer_browser_e2e
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_viewer_browser.py"
                 --server $<TARGET_FILE:adit-server> --map "${fixture}/demo.adm"
                 --manifest "${demo}/manifest.json" --section vlp16_20m_03
                 --out "${CMAKE_CURRENT_BINARY_DIR}/viewer_output")
set_tests_properties(viewer_browser_e2e PROPERTIES FIXTURES_REQUIRED viewer_demo_map TIMEOUT 900
                     LABELS viewer)
add_dependencies(test_viewer adit-server adit-map)
