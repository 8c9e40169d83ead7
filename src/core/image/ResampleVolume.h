#pragma once
// Resampling of a volume onto a grid with new spacing (same direction, same
// physical box). Qt-free; runs on a worker thread with Progress/cancel.
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include "scene/ImageGeometry.h"
#include "util/Progress.h"

namespace hepatica {

enum class Interpolation { Nearest, Linear, Cubic };

struct ResampledImage {
  vtkSmartPointer<vtkImageData> image; // voxel-index image (origin 0, spacing 1)
  ImageGeometry geometry;              // its placement in LPS mm
};

/// The grid with `spacing` covering the same physical box (voxel edges, not
/// centres) as `dims`/`geometry`: same direction, dims = round(extent/spacing).
ImageGeometry resampledGeometry(const int dims[3], const ImageGeometry& geometry, const Vec3& spacing,
                                int newDims[3]);

/// Samples `image` (voxel-index image placed by `geometry`) onto
/// `target` with `targetDims` voxels. Outside the input: its minimum value.
/// Throws Cancelled (and returns nothing) when `progress` is cancelled.
ResampledImage resampleToGrid(vtkImageData* image, const ImageGeometry& geometry, const int targetDims[3],
                              const ImageGeometry& target, Interpolation interpolation,
                              Progress& progress = noProgress());

/// resampledGeometry() + resampleToGrid(). Throws std::invalid_argument for
/// an empty image or non-positive spacing.
ResampledImage resampleVolume(vtkImageData* image, const ImageGeometry& geometry, const Vec3& spacing,
                              Interpolation interpolation, Progress& progress = noProgress());

} // namespace hepatica
