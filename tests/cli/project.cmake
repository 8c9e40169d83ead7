hepatica_add_gtest(test_cli_project SOURCES ${CMAKE_CURRENT_LIST_DIR}/ProjectCliTest.cpp ${CMAKE_CURRENT_LIST_DIR}/LearnLandmarksCliTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AtlasCliTest.cpp ${CMAKE_CURRENT_LIST_DIR}/CurveModelCliTest.cpp LIBS hepatica_core)
target_compile_definitions(test_cli_project PRIVATE HEPATICA_CLI="$<TARGET_FILE:hepatica_cli>")
add_dependencies(test_cli_project hepatica_cli)
