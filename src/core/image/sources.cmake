target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/ResampleVolume.cpp)
