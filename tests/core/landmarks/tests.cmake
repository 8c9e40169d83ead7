# Landmark templates, surface binding and automatic proposal (src/core/landmarks).
hepatica_add_gtest(test_landmarks SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/LandmarkTemplateTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceLandmarksTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LandmarkProposalTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AnteriorRidgeTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PathLandmarksTest.cpp
  LIBS hepatica_core)
