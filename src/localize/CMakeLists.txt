# The Localizer: one scan against one map package (engine + package + CRS).
adit_component(localize PUBLIC_LIBS adit_registration adit_geo Eigen3::Eigen)
if(TARGET adit_map)
  target_link_libraries(adit_localize PUBLIC adit_map)
endif()
find_package(nlohmann_json 3.11 REQUIRED)
target_link_libraries(adit_localize PRIVATE nlohmann_json::nlohmann_json)
