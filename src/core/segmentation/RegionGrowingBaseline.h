#pragma once
// The simple region-growing baseline the issue compares the method with:
// ITK's ConfidenceConnectedImageFilter from the same seeds (mean +- k sd of
// the region, re-estimated for a few iterations), then per-slice hole
// filling. Not part of the method; for the side-by-side table in
// docs/segmentation.md.
#include <array>
#include <vector>

#include "segmentation/Volume.h"

namespace hepatica {

struct RegionGrowingParameters {
  double multiplier = 2.5;     ///< k: the interval is mean +- k sd
  int iterations = 4;          ///< re-estimations of mean and sd from the region
  int initialRadius = 2;       ///< neighbourhood (voxels) around each seed for the first estimate
  bool fillHoles = true;       ///< per slice, like the method's post-processing
  bool largestComponent = true;
};

/// Liver mask on the CT grid; seeds are voxel indices. Throws
/// std::invalid_argument when there is no seed or a seed is outside.
Mask regionGrowingBaseline(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                           const RegionGrowingParameters& params = {}, int threads = 2);

} // namespace hepatica
