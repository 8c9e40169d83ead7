# Module logic: headless.
hepatica_add_gtest(test_modules_logic
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/MarkupsLogicTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/DataLogicTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/ResampleVolumeTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/VolumesLogicTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/ModelsLogicTest.cpp
  LIBS hepatica_markups_logic hepatica_data_logic hepatica_volumes_logic hepatica_models_logic)

# The plugins as the application loads them: needs a display (xvfb-run).
hepatica_add_gtest(test_modules_gui
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/ModulesGuiTest.cpp
  LIBS hepatica_gui
  GUI)
set_target_properties(test_modules_gui PROPERTIES AUTOMOC ON)
add_dependencies(test_modules_gui
  hepatica_module_data hepatica_module_volumes hepatica_module_models hepatica_module_markups)
find_package(Qt6 REQUIRED COMPONENTS Test)
target_link_libraries(test_modules_gui PRIVATE Qt6::Test)

# Module folders with their own tests.
include(${CMAKE_CURRENT_LIST_DIR}/segmenteditor/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/review/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/seeds/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/liversegmentation/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/resection/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/resectionprojection/tests.cmake OPTIONAL)
