# Resection module (src/modules/resection): logic headless, the panel through the main window (xvfb-run).
hepatica_add_gtest(test_resection_module_logic
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/ResectionLogicTest.cpp
  LIBS hepatica_resection_logic)

find_package(Qt6 REQUIRED COMPONENTS Test)
hepatica_add_gtest(test_resection_module_gui
  SOURCES ${CMAKE_SOURCE_DIR}/tests/app/GuiTestMain.cpp ${CMAKE_CURRENT_LIST_DIR}/ResectionGuiTest.cpp
  LIBS hepatica_gui Qt6::Test
  GUI)
add_dependencies(test_resection_module_gui hepatica_module_resection hepatica_module_data hepatica_module_volumes
  hepatica_module_models hepatica_module_markups)
