hepatica_add_module(NAME models
  LOGIC ModelsLogic.cpp
  PANEL ModelsModule.cpp ModelsPanel.cpp
  RESOURCES models.qrc)
target_include_directories(hepatica_module_models PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
