# Module plugins: each folder is one module, built as a Qt plugin into
# <build>/lib/hepatica/modules (the same relative place as when installed).
#
# hepatica_add_module(NAME <name> LOGIC <Qt-free logic sources> PANEL <Qt sources>)
# builds hepatica_<name>_logic (static, testable headless) and the plugin
# hepatica-module-<name>.
function(hepatica_add_module)
  cmake_parse_arguments(M "" "NAME" "LOGIC;PANEL;RESOURCES" ${ARGN})
  set(plugin hepatica_module_${M_NAME})
  if(M_LOGIC)
    add_library(hepatica_${M_NAME}_logic STATIC ${M_LOGIC})
    target_link_libraries(hepatica_${M_NAME}_logic PUBLIC hepatica_core)
    target_include_directories(hepatica_${M_NAME}_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(hepatica_${M_NAME}_logic PRIVATE -Wall -Wextra -Wno-unused-parameter)
  endif()
  add_library(${plugin} MODULE ${M_PANEL} ${M_RESOURCES})
  target_link_libraries(${plugin} PRIVATE hepatica_gui)
  if(M_LOGIC)
    target_link_libraries(${plugin} PRIVATE hepatica_${M_NAME}_logic)
  endif()
  target_include_directories(${plugin} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${plugin} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  set_target_properties(${plugin} PROPERTIES
    OUTPUT_NAME hepatica-module-${M_NAME}
    LIBRARY_OUTPUT_DIRECTORY ${HEPATICA_MODULE_OUTPUT_DIR}
    AUTOMOC ON AUTORCC ON
    INSTALL_RPATH "$ORIGIN/..:$ORIGIN/../..")
  install(TARGETS ${plugin} LIBRARY DESTINATION ${HEPATICA_MODULE_INSTALL_DIR})
  set_property(GLOBAL APPEND PROPERTY HEPATICA_MODULE_TARGETS ${plugin})
endfunction()

file(GLOB module_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${module_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
