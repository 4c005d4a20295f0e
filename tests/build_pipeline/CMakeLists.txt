# adit-map build end to end. test_build_pipeline: the CLI's help and bad input through the
# real binary. build_pipeline_localizes: simulated raw mapping frames -> adit-map build ->
# georef -> pack -> adit-server -> adit localize of simulated sections, within 0.1 m and
# 0.5 deg of the truth. The scenario (a curved drift, raw mapping frames) is simulated once.
adit_test_dir(build_pipeline adit_io)
target_sources(test_build_pipeline PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../common/run_command.cpp")
target_include_directories(test_build_pipeline PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../common")
add_dependencies(test_build_pipeline adit-map)

set(fixture "${PROJECT_BINARY_DIR}/testdata/build_pipeline")
add_test(NAME fixture_build_pipeline_simulate
         COMMAND adit-map simulate --preset curved_drift --seed 1 --mapping-raw --sensors vlp16
                 --lengths 20 --sections 2 --negatives 0 --raw-frames none --map-voxel 0.2
                 --local-voxel 0.1 --quiet --out "${fixture}/scenario")
set_tests_properties(fixture_build_pipeline_simulate PROPERTIES
                     FIXTURES_SETUP build_pipeline_sim TIMEOUT 600)
add_test(NAME build_pipeline_localizes
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_build_pipeline.py"
                 --adit-map $<TARGET_FILE:adit-map> --server $<TARGET_FILE:adit-server>
                 --client $<TARGET_FILE:adit-client> --scenario "${fixture}/scenario"
                 --out "${CMAKE_CURRENT_BINARY_DIR}/build_pipeline_output")
set_tests_properties(build_pipeline_localizes PROPERTIES
                     FIXTURES_REQUIRED build_pipeline_sim TIMEOUT 900 LABELS slam)
