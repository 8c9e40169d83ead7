# hepatica-cli map and register (mapping engineer).
hepatica_add_gtest(test_cli_mapping SOURCES ${CMAKE_CURRENT_LIST_DIR}/MappingCliTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FlashWarningsCliTest.cpp LIBS hepatica_core ${OpenCV_LIBS})
target_compile_definitions(test_cli_mapping PRIVATE HEPATICA_CLI="$<TARGET_FILE:hepatica_cli>")
add_dependencies(test_cli_mapping hepatica_cli)
