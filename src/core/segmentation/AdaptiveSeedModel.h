#pragma once
// A global liver intensity model grown from the seeds (ours, fourth round).
// Each seed's Gaussian (§2.1) is fitted to one N x N patch; on a real
// contrast CT the liver's local mean varies by 40-50 HU between regions
// (perfusion, beam hardening), so a model from one patch covers only the
// region around the seed. Here the seed-connected region of the liver
// probability is grown on the strided VOI grid and a robust Gaussian of its
// [mu, sigma] features (median and MAD) is refitted, a few times; the result
// joins the seed models in P* = max_i P_i.
#include <array>
#include <vector>

#include "segmentation/SeedProbabilityModel.h"

namespace hepatica {

struct AdaptiveModelParameters {
  bool enabled = false;
  int iterations = 4;       ///< refits at most; stops earlier when the region grows < 1 %
  double threshold = 0.1;   ///< region: P* > threshold, 26-connected to a seed
  /// The model's deviations are spreadScale x 1.4826 MAD of the region's
  /// features (the region is P*-truncated, so the plain MAD under-estimates).
  double spreadScale = 1.5;
  /// The sigma (texture) feature's variance is at most the widest seed
  /// model's: a region that grew across an organ border gains windows of high
  /// deviation, and capping their spread stops the growth there.
  bool textureFromSeeds = true;
  /// The global model is used only when its region holds at least this many
  /// times the samples of the seeds' own region: where the seeds already
  /// cover the liver (the phantoms) it would only widen P* into the borders.
  double minGrowth = 1.2;
};

struct AdaptiveModelInfo {
  int refits = 0;
  size_t seedRegionSamples = 0;  ///< the region of the seeds' models alone
  size_t regionSamples = 0;      ///< the region with the global model
  /// 1.4826 MAD of the window mean over that region (HU): the liver's own
  /// slow variation plus the window noise, for SeedModelParameters::meanSpreadFromRegion.
  double regionMeanSpread = 0;
  double regionMeanMedian = 0;  ///< the median of the window mean over that region (HU)
};

/// The global model from strided statistics (`coarse`, from localStatisticsStrided)
/// and the seeds on that grid. `models` are the seeds' own; `floor` is added to both variances.
SeedGaussian growGlobalModel(const LocalStatistics& coarse, const std::vector<std::array<int, 3>>& coarseSeeds,
                             const std::vector<SeedGaussian>& models, const AdaptiveModelParameters& params,
                             double floor, AdaptiveModelInfo* info = nullptr);

/// The deviation of mu a seed model is widened to (SeedModelParameters::meanSpreadFromRegion = k):
/// k x the region's spread of the window mean. With `reach` t > 0 (meanSpreadWithinRegion) at most
/// k x spread - |seedMean - region median| / t: the model's +-t deviations stay inside the region's
/// median +- t k spread, so a seed off the region's middle widens only towards it by what is left
/// (a bright seed's symmetric widening reached the brighter organ next to the liver: the kidney of
/// phantom 1, docs/segmentation.md session 10). 0 when nothing is left.
double regionMeanDeviationFloor(double seedMean, const AdaptiveModelInfo& region, double k, double reach);

} // namespace hepatica
