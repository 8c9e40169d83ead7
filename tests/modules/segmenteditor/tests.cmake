# Segment Editor: logic headless, and the module in the main window (xvfb).
hepatica_add_gtest(test_segmenteditor_logic
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/SegmentEditorLogicTest.cpp
  LIBS hepatica_segmenteditor_logic)

find_package(Qt6 COMPONENTS Test REQUIRED)
hepatica_add_gtest(test_segmenteditor_gui
  SOURCES ${CMAKE_SOURCE_DIR}/tests/app/shell/QtTestMain.cpp ${CMAKE_CURRENT_LIST_DIR}/SegmentEditorGuiTest.cpp
  LIBS hepatica_gui Qt6::Test
  GUI)
add_dependencies(test_segmenteditor_gui hepatica_module_segmenteditor hepatica_module_data)
