#pragma once
// Carrying a curve onto a surface that is not the one it was drawn on (a
// repaired and remeshed copy of it, or a surface it was only placed near):
// the curve is resampled along its length and every sample moved to its
// closest surface point, so the result lies on the new surface wherever the
// old one was, however the triangles changed. The displacements say how far
// the surfaces disagree along the curve.
#include <vtkPolyData.h>

#include "resection/ResectionPaths.h"

namespace hepatica {

struct SnappedCurve {
  SurfaceCurve curve;           ///< on the surface, same name and closedness
  double maxDisplacement = 0;   ///< mm, largest move of a sample onto the surface
  double meanDisplacement = 0;  ///< mm
};

/// `spacing` mm between samples along the curve (> 0; both ends kept).
/// Throws std::invalid_argument for a curve without points, a non-positive
/// spacing, or a surface without triangles.
SnappedCurve snapCurveToSurface(const SurfaceCurve& curve, vtkPolyData* surface, double spacing = 1.0);

} // namespace hepatica
