hepatica_add_gtest(test_cli_resection SOURCES ${CMAKE_CURRENT_LIST_DIR}/ResectionCliTest.cpp LIBS hepatica_core)
target_compile_definitions(test_cli_resection PRIVATE HEPATICA_CLI="$<TARGET_FILE:hepatica_cli>")
add_dependencies(test_cli_resection hepatica_cli)
