hepatica_add_module(NAME surface
  LOGIC SurfaceLogic.cpp
  PANEL SurfaceModule.cpp SurfacePanel.cpp)
target_include_directories(hepatica_module_surface PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
