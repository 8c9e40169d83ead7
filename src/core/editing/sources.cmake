target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/LabelRegion.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SegmentEditing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VoxelChange.cpp)
