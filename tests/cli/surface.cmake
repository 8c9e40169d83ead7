hepatica_add_gtest(test_cli_surface SOURCES ${CMAKE_CURRENT_LIST_DIR}/SurfaceCliTest.cpp LIBS hepatica_core)
target_compile_definitions(test_cli_surface PRIVATE HEPATICA_CLI="$<TARGET_FILE:hepatica_cli>")
target_include_directories(test_cli_surface PRIVATE ${CMAKE_SOURCE_DIR}/tests/core/mesh)
add_dependencies(test_cli_surface hepatica_cli)
