find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Concurrent)
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

# hepatica_gui: views, main window, module interface and registry; shared so
# that module plugins and the application use one copy of it.
add_library(hepatica_gui SHARED)
# Headers are included as "shell/X.h" and "views/X.h".
target_include_directories(hepatica_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hepatica_gui PUBLIC hepatica_core Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
  Qt6::Concurrent)
target_compile_options(hepatica_gui PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_compile_definitions(hepatica_gui PRIVATE
  HEPATICA_MODULE_INSTALL_SUBDIR="${HEPATICA_MODULE_INSTALL_DIR}")
set_target_properties(hepatica_gui PROPERTIES OUTPUT_NAME hepatica-gui)
install(TARGETS hepatica_gui LIBRARY DESTINATION ${HEPATICA_LIB_INSTALL_DIR})

include(views/sources.cmake OPTIONAL)
include(shell/sources.cmake OPTIONAL)

add_executable(hepatica main.cpp)
target_link_libraries(hepatica PRIVATE hepatica_gui)
target_compile_definitions(hepatica PRIVATE HEPATICA_VERSION="${PROJECT_VERSION}")
install(TARGETS hepatica RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
