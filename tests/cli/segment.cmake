hepatica_add_gtest(test_cli_segment SOURCES ${CMAKE_CURRENT_LIST_DIR}/SegmentCliTest.cpp LIBS hepatica_core)
target_compile_definitions(test_cli_segment PRIVATE HEPATICA_CLI="$<TARGET_FILE:hepatica_cli>")
add_dependencies(test_cli_segment hepatica_cli)
