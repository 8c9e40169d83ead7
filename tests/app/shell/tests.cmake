find_package(Qt6 COMPONENTS Test REQUIRED)
hepatica_add_gtest(test_shell
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/QtTestMain.cpp
    ${CMAKE_CURRENT_LIST_DIR}/TaskRunnerTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/MainWindowTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/DemoCaseCacheTest.cpp
  LIBS hepatica_gui Qt6::Test
  GUI)
# The main window test loads the real module plugins.
add_dependencies(test_shell hepatica)
get_property(module_targets GLOBAL PROPERTY HEPATICA_MODULE_TARGETS)
if(module_targets)
  add_dependencies(test_shell ${module_targets})
endif()
target_compile_definitions(test_shell PRIVATE HEPATICA_APP="$<TARGET_FILE:hepatica>")
