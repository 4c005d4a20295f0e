# The engine library `adit`, built from components so that each links only what it
# uses (PCL stays in the registration component).

adit_component(io PUBLIC_LIBS Eigen3::Eigen PRIVATE_LIBS ${LZF_LIBRARY})
target_sources(adit_io PRIVATE core/cloud.cpp)
target_include_directories(adit_io SYSTEM PRIVATE ${LZF_INCLUDE_DIR})

add_library(adit INTERFACE)
target_link_libraries(adit INTERFACE adit_io)

foreach(component IN ITEMS geo registration map sim slam localize)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt")
    target_link_libraries(adit INTERFACE adit_${component})
  endif()
endforeach()
