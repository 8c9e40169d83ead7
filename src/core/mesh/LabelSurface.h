#pragma once
// A closed triangle surface of a binary mask (a segment), in LPS mm.
#include <vtkSmartPointer.h>

#include "scene/ImageGeometry.h"
#include "util/Progress.h"

class vtkImageData;
class vtkPolyData;

namespace hepatica {

struct LabelSurfaceOptions {
  /// Gaussian pre-smoothing of the mask in voxels; 0 = none. A little
  /// smoothing turns the voxel staircase into a surface that keeps the volume.
  double maskSmoothingVoxels = 0.8;
  /// Windowed-sinc smoothing iterations (volume-preserving); 0 = none.
  int smoothingIterations = 15;
  double passBand = 0.1;
  /// Decimate to about this many vertices; 0 = keep all.
  int targetVertices = 0;
  bool computeNormals = true;
};

/// `mask` is indexed by voxel (origin 0, spacing 1), nonzero = inside; the
/// geometry places it in LPS. The result is closed even where the mask
/// touches the image border, and its triangles face outward.
vtkSmartPointer<vtkPolyData> surfaceFromMask(vtkImageData* mask, const ImageGeometry& geometry,
                                             const LabelSurfaceOptions& options = {},
                                             Progress& progress = noProgress());

} // namespace hepatica
