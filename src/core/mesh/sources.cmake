target_sources(hepatica_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/MeshTopology.cpp ${CMAKE_CURRENT_LIST_DIR}/LabelSurface.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceLocator.cpp)
# Surface preparation (docs/surface.md). In this folder CGAL is included by CgalMeshOps.cpp
# (Polygon_mesh_processing) and HandleCutting.cpp (Surface_mesh_topology) only; outside it by
# mapping/CoarseSphereMesh.cpp (convex hull, linked in mapping/sources.cmake). Eigen3_support: hole fairing.
target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/CgalMeshOps.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MeshRepair.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceSmoothing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/IsotropicRemeshing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfacePreparation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VolumetricRebuild.cpp
  ${CMAKE_CURRENT_LIST_DIR}/HandleCutting.cpp)
target_link_libraries(hepatica_core PRIVATE CGAL::CGAL CGAL::Eigen3_support)
