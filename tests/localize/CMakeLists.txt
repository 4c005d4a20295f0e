find_package(nlohmann_json 3.11 REQUIRED)
adit_test_dir(localize adit_localize FIXTURES localize_map)
target_link_libraries(test_localize PRIVATE nlohmann_json::nlohmann_json)

# A small simulated mine and its map package, made once for the tests that need them.
set(fixture "${PROJECT_BINARY_DIR}/testdata/localize")
add_test(NAME fixture_localize_simulate
         COMMAND adit-map simulate --preset intersection --seed 5 --sensors vlp16 zeb_revo ipad
                 --lengths 20 --raw-frames none --quiet --out "${fixture}/scenario")
add_test(NAME fixture_localize_pack
         COMMAND adit-map pack "${fixture}/scenario/map/map_grid.las"
                 --trajectory "${fixture}/scenario/map/trajectory_grid.tum" --crs EPSG:32652
                 -o "${fixture}/map.adm")
set_tests_properties(fixture_localize_simulate PROPERTIES FIXTURES_SETUP localize_sim TIMEOUT 900)
set_tests_properties(fixture_localize_pack PROPERTIES FIXTURES_SETUP localize_map
                     FIXTURES_REQUIRED localize_sim TIMEOUT 600)
