target_sources(hepatica_gui PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/Module.h
  ${CMAKE_CURRENT_LIST_DIR}/ModuleContext.h
  ${CMAKE_CURRENT_LIST_DIR}/ModuleRegistry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/TaskRunner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MainWindow.cpp)
