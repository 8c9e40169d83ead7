hepatica_add_module(NAME volumes
  LOGIC VolumesLogic.cpp
  PANEL VolumesModule.cpp VolumesPanel.cpp
  RESOURCES volumes.qrc)
target_include_directories(hepatica_module_volumes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
