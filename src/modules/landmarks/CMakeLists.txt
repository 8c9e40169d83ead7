hepatica_add_module(NAME landmarks
  LOGIC LandmarksLogic.cpp
  PANEL LandmarksModule.cpp LandmarksPanel.cpp
  RESOURCES landmarks.qrc)
target_link_libraries(hepatica_landmarks_logic PUBLIC hepatica_markups_logic)
target_include_directories(hepatica_module_landmarks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
