# Spherical mapping (src/core/mapping). Mapping engineer.
hepatica_add_gtest(test_mapping SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/SphericalConformalMapTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ConstrainedSystemTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SerialOpenMPTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/TwoWayCholeskyTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MeshAdjacencyTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FlashRegistrationTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LandmarkFlowTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BeltramiRelaxationTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CoarseToFineTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SharedLiverMeshTest.cpp
  LIBS hepatica_core)
# SerialOpenMPTest opens OpenMP regions of its own.
if(OpenMP_CXX_FOUND)
  target_link_libraries(test_mapping PRIVATE OpenMP::OpenMP_CXX)
endif()
# Shape-feature refinement of a spherical correspondence (tsmcn-validation engineer).
hepatica_add_gtest(test_feature_spherical_registration SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/FeatureSphericalRegistrationTest.cpp
  LIBS hepatica_core)
