hepatica_add_gtest(test_mesh SOURCES ${CMAKE_CURRENT_LIST_DIR}/MeshTopologyTest.cpp ${CMAKE_CURRENT_LIST_DIR}/LabelSurfaceTest.cpp LIBS hepatica_core)
# Surface preparation (repair, smoothing, remeshing; CGAL behind hepatica_core).
hepatica_add_gtest(test_mesh_repair SOURCES ${CMAKE_CURRENT_LIST_DIR}/MeshRepairTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceSmoothingTest.cpp ${CMAKE_CURRENT_LIST_DIR}/IsotropicRemeshingTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfacePreparationTest.cpp ${CMAKE_CURRENT_LIST_DIR}/HandleAndRebuildTest.cpp LIBS hepatica_core)
