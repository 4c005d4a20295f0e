# adit-server: HTTP/JSON localization over Boost.Beast (header-only Beast and Asio).
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

# Everything but main() and the map wiring: transport, routing, JSON, metrics, pool.
add_library(adit_server STATIC
  compute_pool.cpp handler.cpp listener.cpp map_registry.cpp metrics.cpp multipart.cpp
  openapi.cpp options.cpp problem.cpp query.cpp result_json.cpp server.cpp session.cpp
  map_cloud.cpp viewer_assets.cpp viewer_routes.cpp localizer_settings.cpp)
target_include_directories(adit_server PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(adit_server PUBLIC adit_io adit_localize_settings Boost::headers CLI11::CLI11
                                         nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(adit_server PUBLIC BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
adit_target_defaults(adit_server)

# The web viewer's page (web/**) compiled into the server, regenerated when a file changes.
file(GLOB_RECURSE web_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/web/*")
set(web_embedded "${CMAKE_CURRENT_BINARY_DIR}/viewer_embedded.cpp")
add_custom_command(OUTPUT "${web_embedded}"
  COMMAND "${CMAKE_COMMAND}" -DWEB_DIR=${PROJECT_SOURCE_DIR}/web -DOUT=${web_embedded}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake"
  DEPENDS ${web_files} "${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake"
  COMMENT "Embedding the web viewer (web/) into adit-server")
target_sources(adit_server PRIVATE "${web_embedded}")

# The real map wiring (map package + Localizer) needs the map and localize components.
add_executable(adit-server main.cpp map_loader.cpp)
target_link_libraries(adit-server PRIVATE adit_server)
if(TARGET adit_map AND TARGET adit_localize AND
   EXISTS "${PROJECT_SOURCE_DIR}/src/localize/localizer.cpp")
  target_link_libraries(adit-server PRIVATE adit_map adit_localize)
  target_compile_definitions(adit-server PRIVATE ADIT_SERVER_HAS_LOCALIZER=1)
endif()
adit_target_defaults(adit-server)
