# Spherical conformal maps, FLASH landmark-aligned maps and registration
# through the sphere (docs/mapping.md). Mapping engineer.
target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/TriMesh.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MeshAdjacency.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ConstrainedSystem.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SerialOpenMP.cpp
  ${CMAKE_CURRENT_LIST_DIR}/TwoWayCholesky.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MappingGeometry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LinearBeltramiSolver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SphericalConformalMap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MobiusNormalization.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MapQuality.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MapQualityPlot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MobiusFit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CoarseSphereMesh.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FlashMap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LandmarkFlow.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BeltramiRelaxation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MappingLandmarks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MappingPipeline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SphereLocator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SphericalRegistration.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FeatureSphericalRegistration.cpp)
# Eigen is PUBLIC: the mapping headers expose Eigen matrices. CGAL: the convex
# hull in CoarseSphereMesh.cpp (header-only use; also linked by mesh/).
target_link_libraries(hepatica_core PUBLIC Eigen3::Eigen PRIVATE Hepatica::CHOLMOD CGAL::CGAL)
