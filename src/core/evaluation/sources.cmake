target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/DistanceTransform.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SegmentationMetrics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceDistanceMap.cpp)
target_sources(hepatica_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/EvaluationReport.cpp)
