#pragma once
// Where a label lies in a label image, and that part cut out: surfaces,
// distance maps and connected components then work on the label's bounding
// box instead of the whole grid (a liver fills a few percent of a CT).
#include <string>

#include <vtkSmartPointer.h>

#include "scene/ImageGeometry.h"
#include "segmentation/Volume.h"

class vtkImageData;

namespace hepatica {

class SegmentationNode;

/// The half-open voxel box of the voxels equal to `label` (any nonzero voxel
/// when label is 0) of a one-component image of any scalar type; an empty
/// box when there are none.
Box labelBounds(vtkImageData* image, int label);

/// `box` grown by `margin` voxels on every side and clipped to `dims`.
Box grownBox(const Box& box, int margin, const int dims[3]);

struct CroppedMask {
  vtkSmartPointer<vtkImageData> mask; ///< unsigned char 0/1 in voxel indices; null when the label is empty
  ImageGeometry geometry;             ///< places the crop: origin at box.lo
  Box box;                            ///< the crop in the source grid's voxel indices
};

/// The voxels of `label` (0 = any nonzero) inside their bounding box grown by
/// `margin` voxels, as a 0/1 mask placed by its own geometry.
CroppedMask cropLabel(vtkImageData* image, const ImageGeometry& geometry, int label, int margin = 1);

/// The same for one segment of a segmentation node (std::invalid_argument
/// for an unknown segment ID).
CroppedMask cropSegment(const SegmentationNode& node, const std::string& segmentId, int margin = 1);

} // namespace hepatica
