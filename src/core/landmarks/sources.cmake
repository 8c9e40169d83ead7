# Landmark templates, snapping to surfaces and automatic proposal
# (docs/landmarks.md). The built-in templates are JSON resources compiled in.
set(_lm_resources
  ${CMAKE_SOURCE_DIR}/resources/landmarks/hepatectomy-11.landmarks.json
  ${CMAKE_SOURCE_DIR}/resources/landmarks/shape-model-11.landmarks.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_lm_resources})
list(GET _lm_resources 0 _lm0)
list(GET _lm_resources 1 _lm1)
file(READ ${_lm0} HEPATICA_LM_TEMPLATE_0)
file(READ ${_lm1} HEPATICA_LM_TEMPLATE_1)
configure_file(${CMAKE_CURRENT_LIST_DIR}/BuiltInLandmarkTemplates.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/BuiltInLandmarkTemplates.cpp @ONLY)
target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_BINARY_DIR}/generated/BuiltInLandmarkTemplates.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LandmarkTemplate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceLandmarks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LandmarkProposal.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AnteriorRidge.cpp
  ${CMAKE_CURRENT_LIST_DIR}/RidgeNotch.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PathLandmarks.cpp)
install(FILES ${_lm_resources} DESTINATION share/hepatica/landmarks)
