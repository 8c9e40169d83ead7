hepatica_add_gtest(test_cli SOURCES ${CMAKE_CURRENT_LIST_DIR}/CliTest.cpp LIBS hepatica_core)
target_compile_definitions(test_cli PRIVATE HEPATICA_CLI="$<TARGET_FILE:hepatica_cli>")
add_dependencies(test_cli hepatica_cli)
include(${CMAKE_CURRENT_LIST_DIR}/evaluate.cmake)
