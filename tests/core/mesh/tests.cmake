hepatica_add_gtest(test_mesh SOURCES ${CMAKE_CURRENT_LIST_DIR}/MeshTopologyTest.cpp ${CMAKE_CURRENT_LIST_DIR}/LabelSurfaceTest.cpp LIBS hepatica_core)
