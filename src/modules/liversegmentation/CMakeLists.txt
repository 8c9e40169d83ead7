hepatica_add_module(NAME liversegmentation
  LOGIC LiverSegmentationLogic.cpp
  PANEL LiverSegmentationModule.cpp LiverSegmentationPanel.cpp
  RESOURCES liversegmentation.qrc)
# The seed list chooser follows the Seeds module's convention (SeedsLogic::isSeedList).
target_link_libraries(hepatica_liversegmentation_logic PUBLIC hepatica_seeds_logic)
target_include_directories(hepatica_module_liversegmentation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
