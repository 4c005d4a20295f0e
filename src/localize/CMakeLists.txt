# The Localizer: one scan against one map package (engine + package + CRS).
adit_component(localize PUBLIC_LIBS adit_registration adit_geo Eigen3::Eigen)
if(TARGET adit_map)
  target_link_libraries(adit_localize PUBLIC adit_map)
endif()
find_package(nlohmann_json 3.11 REQUIRED)
target_link_libraries(adit_localize PRIVATE nlohmann_json::nlohmann_json)

# Its settings table (settings.hpp) on its own: headers only, so that the server's option
# parsing links it without the engine.
set(settings_sources "${CMAKE_CURRENT_SOURCE_DIR}/localize/settings.cpp"
                     "${CMAKE_CURRENT_SOURCE_DIR}/localize/settings_table.cpp"
                     "${CMAKE_CURRENT_SOURCE_DIR}/localize/settings_doc.cpp")
get_target_property(localize_sources adit_localize SOURCES)
list(REMOVE_ITEM localize_sources ${settings_sources})
set_target_properties(adit_localize PROPERTIES SOURCES "${localize_sources}")
add_library(adit_localize_settings STATIC ${settings_sources})
target_include_directories(adit_localize_settings PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(adit_localize_settings PUBLIC Eigen3::Eigen)
set_target_properties(adit_localize_settings PROPERTIES POSITION_INDEPENDENT_CODE ON)
adit_target_defaults(adit_localize_settings)
target_link_libraries(adit_localize PUBLIC adit_localize_settings)
