hepatica_add_gtest(test_scene
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/SceneTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/UndoStackTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/NodesTest.cpp
  LIBS hepatica_core)
