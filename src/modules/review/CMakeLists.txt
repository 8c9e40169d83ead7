hepatica_add_module(NAME review
  LOGIC ReviewLogic.cpp
  PANEL ReviewModule.cpp ReviewPanel.cpp
  RESOURCES review.qrc)
target_include_directories(hepatica_module_review PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
