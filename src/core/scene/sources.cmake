target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/Node.cpp
  ${CMAKE_CURRENT_LIST_DIR}/Scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/UndoStack.cpp
  ${CMAKE_CURRENT_LIST_DIR}/NodeFactory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ImageGeometry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/DisplayNode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/DisplayableNode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/TransformNode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VolumeNode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SegmentationNode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ModelNode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MarkupsNode.cpp)
