#pragma once
// Resection paths on the liver surface: where the surface crosses the
// boundary between two groups of functional segments (e.g. the middle
// hepatic vein's path is the boundary between segments V/VIII and IV),
// traced as ordered polylines through the crossed mesh edges.
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "mapping/TriMesh.h"
#include "resection/LiverGrid.h"

namespace hepatica {

class MarkupsNode;

struct SurfaceCurve {
  std::string name;
  std::vector<Vec3> points; ///< LPS mm, in order
  bool closed = false;
  double length() const;
};

struct PathDefinition {
  std::string name;
  std::vector<int> sideA, sideB; ///< segment numbers on either side
};
/// LHV (IV | II, III), MHV (V, VIII | IV), RHV (VI, VII | V, VIII),
/// LPV (II | III), RPV (V, VI | VII, VIII).
const std::vector<PathDefinition>& standardResectionPaths();

/// Segment of every mesh vertex: the label of the nearest labelled voxel
/// within `searchVoxels` (surface vertices lie up to half a voxel outside
/// the mask); 0 when there is none.
std::vector<int> vertexSegments(const TriMesh& mesh, const PlacedMask& labels, int searchVoxels = 3);

/// Every connected piece of the boundary between the two sides, longest
/// first. Points are mid-points of the crossed edges, so consecutive points
/// share a triangle and the polyline lies on the surface. Open curves start
/// at their superior end.
std::vector<SurfaceCurve> boundaryCurves(const TriMesh& mesh, const std::vector<int>& vertexLabel,
                                         const PathDefinition& path);

/// Points every `spacing` mm along the polyline (ends kept).
std::vector<Vec3> resamplePolyline(const std::vector<Vec3>& points, bool closed, double spacing);

/// An OpenCurve/ClosedCurve markup named after the curve, one control point per curve point.
vtkSmartPointer<MarkupsNode> curveToMarkups(const SurfaceCurve& curve);
/// The inverse: a curve named after the markup, its control points in order
/// (closed for a ClosedCurve); throws std::invalid_argument for a markup that
/// is not a curve or has no points.
SurfaceCurve curveFromMarkups(const MarkupsNode& node);

} // namespace hepatica
