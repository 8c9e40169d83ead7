# Hepatectomy planning (src/core/resection).
hepatica_add_gtest(test_resection SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/FunctionalSegmentsTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceCurvesTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VirtualResectionTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BendableSurfaceTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PatientResectionTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ProjectionTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AnnotationTransferTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MeanShapeAtlasTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CurveRefinementTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/NotchAnchorTest.cpp
  LIBS hepatica_core)

# Curves carried onto prepared surfaces and the tsmcn projection pipeline on shared livers (skips without ../shared/data).
hepatica_add_gtest(test_tsmcn_projection SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/TsmcnProjectionTest.cpp
  LIBS hepatica_core)
