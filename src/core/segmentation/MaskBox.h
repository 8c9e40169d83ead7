#pragma once
// The box around the object of a mask, for stages that work on the object's
// neighbourhood only. Apart from Volume.h, which nearly every file includes.
#include "segmentation/Volume.h"

namespace hepatica {

/// Bounding box of the nonzero voxels grown by `margin` voxels on every side
/// (clamped to the mask); an empty Box when the mask has none.
Box nonzeroBox(const Mask& m, int margin);

} // namespace hepatica
