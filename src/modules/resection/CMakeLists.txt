hepatica_add_module(NAME resection
  LOGIC ResectionLogic.cpp
  PANEL ResectionModule.cpp ResectionPanel.cpp)
target_include_directories(hepatica_resection_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(hepatica_module_resection PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
