target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/Implicit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PhantomLayout.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LiverShape.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VesselTree.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PhantomAnatomy.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PhantomRasterizer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AbdominalPhantom.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PhantomVessels.cpp)
