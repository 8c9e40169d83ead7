hepatica_add_module(NAME seeds
  LOGIC SeedsLogic.cpp
  PANEL SeedsModule.cpp SeedsPanel.cpp SeedViewInteractor.cpp
  RESOURCES seeds.qrc)
# Seeds are markups: the edits go through the Markups module's logic.
target_link_libraries(hepatica_seeds_logic PUBLIC hepatica_markups_logic)
target_include_directories(hepatica_module_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
