hepatica_add_gtest(test_editing
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/SegmentEditingTest.cpp ${CMAKE_CURRENT_LIST_DIR}/VoxelChangeTest.cpp
  LIBS hepatica_core)
