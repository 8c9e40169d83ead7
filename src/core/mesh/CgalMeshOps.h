#pragma once
// The only door to CGAL's Polygon_mesh_processing. Every CGAL template is
// instantiated in CgalMeshOps.cpp alone (they compile very slowly), behind
// plain structs: no CGAL type appears in any header.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

/// Points and triangles by index: the exchange format with CGAL.
struct TriangleSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::int64_t, 3>> triangles;
};

/// Polygons of the mesh (fan-triangulated); lines and vertices are dropped.
TriangleSoup soupFromPolyData(vtkPolyData* mesh);
vtkSmartPointer<vtkPolyData> polyDataFromSoup(const TriangleSoup& soup);
/// Signed enclosed volume (divergence theorem); > 0 for an outward-oriented closed mesh.
double signedVolume(const TriangleSoup& soup);
double surfaceArea(const TriangleSoup& soup);

namespace cgal {

struct RepairSettings {
  bool keepLargestComponent = true;
  bool removeSelfIntersections = true;
  bool fillHoles = true;
  bool fairHoles = true;
  /// Remove-and-refill rounds for self-intersections (MeshFix's loop).
  int maxCleanupRounds = 10;
  /// Cut out and refill pleats (faces folded back onto their neighbours) in
  /// the same loop: the conformal map folds at them.
  bool cutPleats = true;
};

/// What each step of cgal::repair changed (filled into MeshRepairReport).
struct RepairCounts {
  size_t mergedVertices = 0;       // exact duplicate points merged
  size_t degenerateFaces = 0;      // faces with a repeated vertex or zero area
  size_t duplicateFaces = 0;       // faces on the same three vertices as another
  size_t isolatedVertices = 0;     // points used by no face
  size_t reorientedFaces = 0;      // faces flipped to agree with their neighbours
  size_t nonManifoldVertices = 0;  // vertices duplicated to make the surface manifold
  size_t stitchedEdges = 0;        // border edge pairs sewn back together
  size_t componentsBefore = 0, componentsAfter = 0;
  size_t facesDroppedWithComponents = 0;
  double areaDroppedWithComponents = 0;
  size_t selfIntersectionsFound = 0;     // intersecting face pairs in the input
  size_t selfIntersectionsRemaining = 0; // after repair
  size_t facesRemovedAroundDefects = 0;  // cut out around intersections, pinches and pleats, then refilled
  size_t pleatFacesFound = 0;            // faces at pleats (folded back) before the cut
  int cleanupRounds = 0;                 // remove-and-refill rounds that were needed
  size_t holesFound = 0, holesClosed = 0, holesFairingFailed = 0;
  size_t holeFacesAdded = 0;
  bool orientationReversed = false; // the whole surface faced inward
  std::vector<std::string> notes;
};

/// Soup-level cleanup, then mesh-level repair (see docs/surface.md for the order).
/// Throws std::invalid_argument when nothing usable is left.
RepairCounts repair(TriangleSoup& soup, const RepairSettings& settings, Progress& progress);

/// Cuts a closed manifold soup open around `vertices` (every face touching
/// one), removes the fans and loose pieces that leaves, fills the holes and
/// then removes the self-intersections and pleats the fill made, as repair()
/// does. Counts: facesRemovedAroundDefects, holesFound/Closed, holeFacesAdded.
RepairCounts cutAroundAndRefill(TriangleSoup& soup, const std::vector<std::int64_t>& vertices,
                                const RepairSettings& settings);

/// Geometric checks of a soup that is already a manifold polygon mesh;
/// returns false (and leaves counts 0) when it is not one.
struct GeometryCheck {
  bool isPolygonMesh = false;
  size_t degenerateFaces = 0;
  size_t selfIntersections = 0;
  bool outward = true; // only meaningful for a closed mesh
};
GeometryCheck checkGeometry(const TriangleSoup& soup, bool selfIntersections);

/// PMP::isotropic_remeshing of a closed manifold soup to the target edge length.
TriangleSoup isotropicRemesh(const TriangleSoup& soup, double edgeLength, int iterations);

} // namespace cgal
} // namespace hepatica
