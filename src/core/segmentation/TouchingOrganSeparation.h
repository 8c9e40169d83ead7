#pragma once
// Stage 5a (our addition, not in the paper): 3D separation of organs that
// touch the liver (spleen, kidney, pancreas) by their neck, grown from the
// seeds. The paper's bottleneck rule (eq. 12) judges every slice alone and
// so cuts a lobe off on a run of slices where its section happens to look
// like a nodule; here the neck is found once, in 3D:
//  1. D = Euclidean distance (mm) from every mask voxel to the background;
//  2. cores = the 26-connected components of D >= coreRadiusMM;
//  3. every mask voxel joins a core by flooding in decreasing D (a watershed
//     of -D with the cores as markers): region borders run along the necks;
//  4. the regions holding a seed are liver; a region adjacent to the liver
//     joins it when the saddle between them (the largest D on their common
//     border) is at least mergeRatio x its own peak D, i.e. when it is not
//     beyond a neck narrower than itself. The rest is dropped.
#include <array>
#include <vector>

#include "segmentation/Volume.h"

namespace hepatica {

struct OrganSeparationParameters {
  bool enabled = false;
  double coreRadiusMM = 8.0;  ///< cores: voxels at least this far from the background
  double mergeRatio = 0.6;    ///< saddle / peak above which a region is no organ beyond a neck
  /// Erase the regions not kept (else they are only no longer protected
  /// from the per-slice bottleneck cuts, see regionProtectFraction).
  bool removeRegions = true;
};

struct SeparatedRegion {
  double peakMM = 0;    ///< largest D in the region
  double saddleMM = 0;  ///< largest D on its border with the kept liver (0 = not adjacent)
  size_t voxels = 0;
  bool seed = false;    ///< holds a seed
  bool kept = false;
};

struct OrganSeparationInfo {
  std::vector<SeparatedRegion> regions;
  size_t removedVoxels = 0;
};

/// Euclidean distance (mm, physical spacing) from every voxel of the mask
/// to the nearest background voxel (0 on the background; the outside of
/// the grid counts as background). Exact (separable squared EDT).
Volume<float> distanceInside(const Mask& mask, int threads = 2);

/// Watershed labels of the mask (0 = background or not reached from any
/// core), 1..n = regions; `saddle` (n+1)^2 row-major gets the largest D on
/// every pair's common border, `peak` (n+1) each region's largest D.
Volume<int> coreWatershed(const Mask& mask, const Volume<float>& distance, double coreRadiusMM,
                          std::vector<float>& peak, std::vector<float>& saddle);

/// The regions of the rule below, without changing `mask`: 1 = a kept
/// region, 2 = a dropped one, 0 = background or no region (a part thinner
/// than the cores everywhere).
Mask seedRegions(const Mask& mask, const std::vector<std::array<int, 3>>& seeds, const OrganSeparationParameters& p,
                 int threads = 2, OrganSeparationInfo* info = nullptr);

/// The whole stage on `mask` (in place): keeps the regions of the seeds and
/// those joined to them by a neck at least mergeRatio x their own depth.
/// Voxels of no region (thinner than the cores everywhere) are kept.
/// Seeds are voxel indices on the mask's grid; without seeds nothing changes.
void separateTouchingOrgans(Mask& mask, const std::vector<std::array<int, 3>>& seeds,
                            const OrganSeparationParameters& p, int threads = 2,
                            OrganSeparationInfo* info = nullptr);

} // namespace hepatica
