hepatica_add_module(NAME spheremapping
  LOGIC SphereMappingLogic.cpp
  PANEL SphereMappingModule.cpp SphereMappingPanel.cpp HistogramWidget.cpp)
target_include_directories(hepatica_module_spheremapping PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
