#pragma once
// Signed distance from a segmentation's surface to a reference surface, per
// vertex: the 3D picture of where a segmentation is too large (positive:
// outside the reference) or too small (negative: inside it), as the Review
// module shows it.
//
// Both surfaces are built the same way (mesh/LabelSurface.h surfaceFromMask,
// on each mask's bounding box), so their smoothing biases cancel; the
// distance of a vertex is the exact point-to-triangle distance to the
// reference surface (vtkImplicitPolyDataDistance), signed by the side of the
// reference's outward normals. The two masks may lie on different grids:
// both surfaces are in LPS mm.
#include <vtkSmartPointer.h>
#include <vtkType.h>

#include "mesh/LabelSurface.h"
#include "scene/ImageGeometry.h"
#include "util/Progress.h"

class vtkImageData;
class vtkPolyData;

namespace hepatica {

/// Name of the point array holding the signed distance (mm).
inline constexpr const char* kSignedDistanceArray = "SignedDistance";

struct SurfaceDistanceOptions {
  /// Surface construction for both masks (defaults: those of the 3D view).
  LabelSurfaceOptions surface;
};

struct SurfaceDistanceMap {
  /// The segmentation's surface in LPS with the point array kSignedDistanceArray.
  vtkSmartPointer<vtkPolyData> surface;
  double minimum = 0, maximum = 0; ///< signed extremes (mm)
  double meanAbsolute = 0;         ///< mean |distance| over the vertices (mm)
  double rms = 0;                  ///< sqrt(mean distance^2) over the vertices (mm)
  /// The vertex of largest |distance| and where it is (for "jump to the largest error").
  vtkIdType largestErrorVertex = -1;
  Vec3 largestErrorPoint{0, 0, 0};
  double largestError = 0;         ///< signed distance at that vertex
};

/// `segmentation` and `reference`: one-component images in voxel indices
/// placed by their geometries; object = voxels equal to the label, or every
/// nonzero voxel for label 0. std::invalid_argument names the empty mask
/// when either has no object voxel. Cancellable through `progress`.
SurfaceDistanceMap surfaceDistanceMap(vtkImageData* segmentation, const ImageGeometry& segmentationGeometry,
                                      int segmentationLabel, vtkImageData* reference,
                                      const ImageGeometry& referenceGeometry, int referenceLabel,
                                      const SurfaceDistanceOptions& options = {}, Progress& progress = noProgress());

} // namespace hepatica
