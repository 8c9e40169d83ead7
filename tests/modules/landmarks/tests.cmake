# Surface, Landmarks and Spherical Mapping modules (src/modules/surface, landmarks, spheremapping).
hepatica_add_gtest(test_registration_modules_logic
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/LandmarksLogicTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/SphereMappingLogicTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/SurfaceLogicTest.cpp
  LIBS hepatica_landmarks_logic hepatica_spheremapping_logic hepatica_surface_logic)

hepatica_add_gtest(test_registration_modules_gui
  SOURCES
    ${CMAKE_SOURCE_DIR}/tests/app/GuiTestMain.cpp
    ${CMAKE_CURRENT_LIST_DIR}/RegistrationModulesGuiTest.cpp
  LIBS hepatica_gui Qt6::Test
  GUI)
add_dependencies(test_registration_modules_gui hepatica_module_landmarks hepatica_module_spheremapping
  hepatica_module_surface)
