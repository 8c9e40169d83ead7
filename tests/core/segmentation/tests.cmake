hepatica_add_gtest(test_segmentation SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/VolumeTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SeedProbabilityModelTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MultiSliceRelaxationLabelingTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LocalAnisotropyTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LiverGraphCutTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AnatomicalPostProcessingTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LiverSegmentationPipelineTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PhantomAccuracyTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SegmentationImprovementsTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/TouchingOrganSeparationTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/WindowCompensationTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AdaptiveSeedModelTest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BoundaryRefinementTest.cpp
  LIBS hepatica_core ${OpenCV_LIBS})
