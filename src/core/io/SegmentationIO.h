#pragma once
// Reading and writing segmentations: Slicer's .seg.nrrd (3D, or 4D with a
// list axis holding several layers) and plain labelmap volumes in any
// volume format (each label becomes a segment).
#include <string>

#include <vtkSmartPointer.h>

#include "io/IOCommon.h"
#include "io/VolumeIO.h"

namespace hepatica {
class SegmentationNode;
}

namespace hepatica::io {

struct SegmentationReadOptions {
  /// Plain labelmaps: 0 = every nonzero label becomes its own segment
  /// ("Label N"); otherwise only that label (an IOError when absent).
  /// Ignored for files with Slicer segment metadata.
  int labelValue = 0;
  std::uint64_t maxBytes = VolumeReadOptions{}.maxBytes;
};

/// .seg.nrrd / .seg.nhdr / .nrrd with Segment keys, or a labelmap in
/// .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd.
vtkSmartPointer<SegmentationNode> readSegmentation(const std::string& path, const SegmentationReadOptions& options = {});

/// .seg.nrrd / .seg.nhdr: Slicer's format with every layer and segment
/// property. Other volume extensions: one plain labelmap (each segment's
/// label value, or its index + 1 when label values repeat across layers);
/// an IOError when segments overlap.
void writeSegmentation(const SegmentationNode& segmentation, const std::string& path, const WriteOptions& options = {});

} // namespace hepatica::io
