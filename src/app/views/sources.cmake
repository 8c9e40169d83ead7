# The view layer: VTK render windows hosted in Qt6 QOpenGLWidgets, slice and
# 3D views, displayable managers and layouts.
target_sources(hepatica_gui PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/VtkOpenGLWidget.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SliceCursor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ViewUtils.cpp
  ${CMAKE_CURRENT_LIST_DIR}/DisplayableManager.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SliceDisplayableManagers.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SliceView.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ThreeDDisplayableManagers.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ThreeDView.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ViewLayout.cpp
  # Headers listed so AUTOMOC sees the Q_OBJECT classes.
  ${CMAKE_CURRENT_LIST_DIR}/VtkOpenGLWidget.h
  ${CMAKE_CURRENT_LIST_DIR}/SliceCursor.h
  ${CMAKE_CURRENT_LIST_DIR}/SliceView.h
  ${CMAKE_CURRENT_LIST_DIR}/ThreeDView.h
  ${CMAKE_CURRENT_LIST_DIR}/ViewLayout.h)
# Headers are included as "views/X.h" (src/app on the include path).
target_include_directories(hepatica_gui PUBLIC ${CMAKE_CURRENT_LIST_DIR}/..)
# Registers VTK's object-factory overrides (OpenGL2 renderers, FreeType text)
# for the modules hepatica_gui uses through hepatica_core.
vtk_module_autoinit(TARGETS hepatica_gui MODULES ${VTK_LIBRARIES})
