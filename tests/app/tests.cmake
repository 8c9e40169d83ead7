# GUI tests of the view layer; run under
#   xvfb-run -a -s "-screen 0 1600x1000x24" ./bin/hepatica_test_views
find_package(Qt6 COMPONENTS Test REQUIRED)
if(TARGET hepatica_gui)
  hepatica_add_gtest(hepatica_test_views
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/GuiTestMain.cpp
            ${CMAKE_CURRENT_LIST_DIR}/SliceViewTest.cpp
            ${CMAKE_CURRENT_LIST_DIR}/ThreeDViewTest.cpp
            ${CMAKE_CURRENT_LIST_DIR}/ViewLayoutTest.cpp
            ${CMAKE_CURRENT_LIST_DIR}/TwoThreeDViewsTest.cpp
    LIBS hepatica_gui Qt6::Test
    GUI)
  # Stacking of overlay volumes and segmentation fills (editing engineer).
  hepatica_add_gtest(hepatica_test_slice_layers
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/GuiTestMain.cpp ${CMAKE_CURRENT_LIST_DIR}/SliceLayerOrderTest.cpp
    LIBS hepatica_gui Qt6::Test
    GUI)
endif()
