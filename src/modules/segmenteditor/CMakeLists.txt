hepatica_add_module(NAME segmenteditor
  LOGIC SegmentEditorLogic.cpp
  PANEL SegmentEditorModule.cpp SegmentEditorPanel.cpp SliceEditInteractor.cpp
  RESOURCES segmenteditor.qrc)
target_include_directories(hepatica_module_segmenteditor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
