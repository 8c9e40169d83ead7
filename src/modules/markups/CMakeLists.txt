hepatica_add_module(NAME markups
  LOGIC MarkupsLogic.cpp
  PANEL MarkupsModule.cpp MarkupsPanel.cpp
  RESOURCES markups.qrc)
target_include_directories(hepatica_module_markups PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
