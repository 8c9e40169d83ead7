# hepatica_core: scene graph, file I/O and every algorithm. No Qt here.
add_library(hepatica_core SHARED)
target_include_directories(hepatica_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hepatica_core
  PUBLIC ${VTK_LIBRARIES} nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE ${ITK_LIBRARIES} PkgConfig::LIBZIP ZLIB::ZLIB ${OpenCV_LIBS} PkgConfig::MAXFLOW)
if(OpenMP_CXX_FOUND)
  target_link_libraries(hepatica_core PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(hepatica_core PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(hepatica_core PROPERTIES OUTPUT_NAME hepatica-core
  CXX_VISIBILITY_PRESET default)
install(TARGETS hepatica_core LIBRARY DESTINATION ${HEPATICA_LIB_INSTALL_DIR})

# Each area lists its own sources (keeps parallel work out of one file).
include(util/sources.cmake)
include(scene/sources.cmake)
include(io/sources.cmake OPTIONAL)
include(phantom/sources.cmake OPTIONAL)
include(image/sources.cmake OPTIONAL)
include(mesh/sources.cmake)
include(segmentation/sources.cmake OPTIONAL)
include(evaluation/sources.cmake OPTIONAL)
include(editing/sources.cmake OPTIONAL)
include(mapping/sources.cmake OPTIONAL)
include(landmarks/sources.cmake OPTIONAL)
include(resection/sources.cmake OPTIONAL)
include(plot/sources.cmake OPTIONAL)

# Opening any file as scene nodes (over the format readers in io/).
target_sources(hepatica_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io/DataLoader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/phantom/PhantomScene.cpp)
