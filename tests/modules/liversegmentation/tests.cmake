# Liver Segmentation module logic, headless (a small phantom: a few seconds).
hepatica_add_gtest(test_liversegmentation_logic
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/LiverSegmentationLogicTest.cpp
  LIBS hepatica_liversegmentation_logic)

# The whole path through the main window and the plugins (xvfb-run).
find_package(Qt6 REQUIRED COMPONENTS Test)
hepatica_add_gtest(test_liversegmentation_gui
  SOURCES ${CMAKE_SOURCE_DIR}/tests/app/GuiTestMain.cpp ${CMAKE_CURRENT_LIST_DIR}/LiverSegmentationGuiTest.cpp
  LIBS hepatica_gui hepatica_liversegmentation_logic Qt6::Test
  GUI)
# The plugins it drives and the foundation ones whose panels follow the
# scene (a stale plugin would run against a changed core).
add_dependencies(test_liversegmentation_gui hepatica_module_seeds hepatica_module_liversegmentation
  hepatica_module_data hepatica_module_volumes hepatica_module_models hepatica_module_markups)
