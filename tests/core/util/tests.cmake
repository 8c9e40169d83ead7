# Progress reporting and cancellation inside the long stages (util/Progress).
hepatica_add_gtest(test_cancellation
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/CancellationTest.cpp ${CMAKE_CURRENT_LIST_DIR}/AbandonableWorkTest.cpp
  LIBS hepatica_core)

# Lists typed as text (util/TextList).
hepatica_add_gtest(test_text_list
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/TextListTest.cpp
  LIBS hepatica_core)
