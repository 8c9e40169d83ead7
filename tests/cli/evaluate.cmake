hepatica_add_gtest(test_cli_evaluate SOURCES ${CMAKE_CURRENT_LIST_DIR}/EvaluateCliTest.cpp LIBS hepatica_core ${OpenCV_LIBS})
target_compile_definitions(test_cli_evaluate PRIVATE HEPATICA_CLI="$<TARGET_FILE:hepatica_cli>")
add_dependencies(test_cli_evaluate hepatica_cli)
