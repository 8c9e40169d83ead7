hepatica_add_module(NAME resectionprojection
  LOGIC ResectionProjectionLogic.cpp
  PANEL ResectionProjectionModule.cpp ResectionProjectionPanel.cpp)
target_include_directories(hepatica_module_resectionprojection PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
