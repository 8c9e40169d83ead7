hepatica_add_gtest(test_evaluation SOURCES ${CMAKE_CURRENT_LIST_DIR}/SegmentationMetricsTest.cpp LIBS hepatica_core)
