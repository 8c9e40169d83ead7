target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/BoxStatistics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/NiceTicks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FigureLayout.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SvgWriter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PngWriter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FigureFile.cpp)
