hepatica_add_gtest(test_plot SOURCES ${CMAKE_CURRENT_LIST_DIR}/PlotTest.cpp LIBS hepatica_core ${OpenCV_LIBS})
