#pragma once
// Volume-keeping smoothing of a closed surface: VTK's windowed-sinc filter
// (a low-pass filter on the mesh, Taubin 1995: it does not shrink like
// Laplacian smoothing), then optionally an exact volume restore by scaling.
#include <vtkSmartPointer.h>

#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

struct SmoothingOptions {
  int iterations = 20;
  /// Windowed-sinc pass band in (0, 2]; smaller smooths more.
  double passBand = 0.1;
  /// Scale about the centroid afterwards so the enclosed volume is exactly
  /// the input's (windowed sinc alone keeps it to a fraction of a percent).
  bool restoreVolume = true;
};

struct SmoothingReport {
  int iterations = 0;
  double volumeBefore = 0, volumeAfter = 0;
  /// Relative volume change of the filter alone, before any restore.
  double filterVolumeChange = 0;
  double seconds = 0;
};

/// Keeps the points (number and order) and triangles; only positions move.
vtkSmartPointer<vtkPolyData> smoothSurface(vtkPolyData* mesh, const SmoothingOptions& options = {},
                                           SmoothingReport* report = nullptr, Progress& progress = noProgress());

} // namespace hepatica
