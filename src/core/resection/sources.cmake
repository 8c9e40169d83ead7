# Hepatectomy planning (docs/resection.md): vessel skeletons and branches,
# functional segments, resection paths, virtual resection, surface curves.
target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/LiverGrid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VesselSkeleton.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VesselAnatomy.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FunctionalSegments.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ResectionPaths.cpp
  ${CMAKE_CURRENT_LIST_DIR}/HepatectomyPlan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PlanInputs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ResectionReport.cpp
  ${CMAKE_CURRENT_LIST_DIR}/DrawnCurve.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VirtualResection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BendableResectionSurface.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceGeodesic.cpp
  ${CMAKE_CURRENT_LIST_DIR}/EdgeLabelCurves.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CurveSnapping.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LabelledLiverPreparation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projection/CurveProjection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projection/ProjectionStudy.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projection/SegmentProjection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projection/AnnotationTransfer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projection/MeanShapeAtlas.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projection/CurveLikelihood.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projection/CurveFeatureRefinement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projection/NotchAnchoredCurve.cpp)
