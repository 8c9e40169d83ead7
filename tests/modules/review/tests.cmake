# Review: logic headless, and the module in the main window (xvfb).
hepatica_add_gtest(test_review_logic
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/ReviewLogicTest.cpp
  LIBS hepatica_review_logic)

find_package(Qt6 COMPONENTS Test REQUIRED)
hepatica_add_gtest(test_review_gui
  SOURCES ${CMAKE_SOURCE_DIR}/tests/app/shell/QtTestMain.cpp ${CMAKE_CURRENT_LIST_DIR}/ReviewGuiTest.cpp
  LIBS hepatica_gui Qt6::Test
  GUI)
add_dependencies(test_review_gui hepatica_module_review)
