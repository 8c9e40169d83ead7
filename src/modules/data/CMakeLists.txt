hepatica_add_module(NAME data
  LOGIC DataLogic.cpp DataSave.cpp
  PANEL DataModule.cpp DataPanel.cpp SceneTreeModel.cpp
  RESOURCES data.qrc)
target_include_directories(hepatica_module_data PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
