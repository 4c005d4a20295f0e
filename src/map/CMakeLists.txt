# The map package (.adm): writer, memory-mapped loader, zones, and the pack pipeline.
find_package(octomap REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
adit_component(map PUBLIC_LIBS adit_io adit_geo adit_registration
               PRIVATE_LIBS nlohmann_json::nlohmann_json ${OCTOMAP_LIBRARIES})
target_include_directories(adit_map SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
