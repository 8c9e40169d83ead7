# Seeds module logic, headless.
hepatica_add_gtest(test_seeds_logic
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/SeedsLogicTest.cpp
  LIBS hepatica_seeds_logic)
