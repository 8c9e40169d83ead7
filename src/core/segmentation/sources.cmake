target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/Volume.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MaskBox.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SeedProbabilityModel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MultiSliceRelaxationLabeling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LocalAnisotropy.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FlowGraph.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LiverGraphCut.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AnatomicalPostProcessing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/TouchingOrganSeparation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BoundaryRefinement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/RegionGrowingBaseline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LiverSegmentationPipeline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SeedCheck.cpp
  ${CMAKE_CURRENT_LIST_DIR}/WindowCompensation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AdaptiveSeedModel.cpp)
