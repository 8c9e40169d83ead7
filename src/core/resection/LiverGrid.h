#pragma once
// The voxel grid the hepatectomy planner works on: binary masks (liver,
// vessels, tumours) placed in LPS mm, built from labelmaps or by voxelising
// closed surface meshes, and resampled onto one common grid.
#include <array>
#include <string>

#include <vtkSmartPointer.h>

#include "scene/ImageGeometry.h"
#include "segmentation/MaskBox.h"  // nonzeroBox, used with these grids
#include "segmentation/Volume.h"

class vtkImageData;
class vtkPolyData;

namespace hepatica {

class SegmentationNode;

/// A mask (0/1, x fastest) and its placement; mask.spacing == geometry.spacing.
struct PlacedMask {
  Mask mask;
  ImageGeometry geometry;
  std::array<int, 3> dims() const { return {mask.nx, mask.ny, mask.nz}; }
  Vec3 position(int i, int j, int k) const { return geometry.indexToPhysical({double(i), double(j), double(k)}); }
  double voxelML() const { return mask.spacing[0] * mask.spacing[1] * mask.spacing[2] / 1000.0; }
};

/// An axis-aligned LPS grid with isotropic `spacing` covering `bounds`
/// (xmin, xmax, ymin, ymax, zmin, zmax) plus `margin` mm on every side.
PlacedMask gridCovering(const std::array<double, 6>& bounds, double spacing, double margin);

/// Voxels whose centre lies inside the closed surface (any number of closed
/// components; LPS mm) on `grid`'s placement. The grid's mask is replaced.
void voxeliseSurface(vtkPolyData* surface, PlacedMask& grid);

/// The union of the segments (label 0) or of the segments with one original
/// label value, as a placed mask; `what` names the input in errors.
PlacedMask maskFromSegmentation(const SegmentationNode& node, int label, const std::string& what);

/// `source` sampled (nearest voxel) on `target`'s placement; outside = 0.
Mask resampleNearest(const PlacedMask& source, const PlacedMask& target);

/// The sub-grid [lo, hi) with its placement.
PlacedMask cropPlaced(const PlacedMask& m, const Box& box);

} // namespace hepatica
