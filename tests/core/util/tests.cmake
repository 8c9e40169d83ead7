# Progress reporting and cancellation inside the long stages (util/Progress).
hepatica_add_gtest(test_cancellation
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/CancellationTest.cpp
  LIBS hepatica_core)
