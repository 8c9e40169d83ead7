# Resection Projection module (src/modules/resectionprojection).
hepatica_add_gtest(test_resectionprojection_logic
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/ResectionProjectionLogicTest.cpp
  LIBS hepatica_resectionprojection_logic)

find_package(Qt6 REQUIRED COMPONENTS Test)
hepatica_add_gtest(test_resectionprojection_gui
  SOURCES
    ${CMAKE_SOURCE_DIR}/tests/app/GuiTestMain.cpp
    ${CMAKE_CURRENT_LIST_DIR}/ResectionProjectionGuiTest.cpp
  LIBS hepatica_gui Qt6::Test
  GUI)
add_dependencies(test_resectionprojection_gui hepatica_module_resectionprojection)
