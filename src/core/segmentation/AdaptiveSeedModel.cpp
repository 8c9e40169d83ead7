#include "segmentation/AdaptiveSeedModel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hepatica {

namespace {
// Samples with P* > t 26-connected to the seeds (seeds always count).
std::vector<size_t> connectedRegion(const LocalStatistics& s, const std::vector<std::array<int, 3>>& seeds,
                                    const std::vector<SeedGaussian>& models, double t) {
  const Volume<float>& mu = s.mean;
  Mask state(mu.nx, mu.ny, mu.nz, mu.spacing, 0);  // 0 unknown, 1 in, 2 out
  auto inside = [&](size_t i) { return maxNormalisedDensity(models, mu.data[i], s.stddev.data[i]) > t; };
  std::vector<size_t> region, stack;
  for (const auto& sd : seeds) {
    if (!mu.contains(sd[0], sd[1], sd[2])) throw std::invalid_argument("seed outside the volume");
    const size_t i = mu.index(sd[0], sd[1], sd[2]);
    if (state.data[i] == 1) continue;
    state.data[i] = 1;
    stack.push_back(i);
  }
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    region.push_back(i);
    const int x = int(i % mu.nx), y = int((i / mu.nx) % mu.ny), z = int(i / mu.sliceSize());
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!mu.contains(x + dx, y + dy, z + dz)) continue;
          const size_t j = mu.index(x + dx, y + dy, z + dz);
          if (state.data[j]) continue;
          state.data[j] = inside(j) ? 1 : 2;
          if (state.data[j] == 1) stack.push_back(j);
        }
  }
  return region;
}

double median(std::vector<double>& v) {
  auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Median and 1.4826 MAD of one feature over the region.
std::array<double, 2> robustLocationScale(const Volume<float>& f, const std::vector<size_t>& region) {
  std::vector<double> v;
  v.reserve(region.size());
  for (size_t i : region) v.push_back(f.data[i]);
  const double m = median(v);
  for (auto& x : v) x = std::fabs(x - m);
  return {m, 1.4826 * median(v)};
}
} // namespace

SeedGaussian growGlobalModel(const LocalStatistics& coarse, const std::vector<std::array<int, 3>>& coarseSeeds,
                             const std::vector<SeedGaussian>& models, const AdaptiveModelParameters& params,
                             double floor, AdaptiveModelInfo* info) {
  if (models.empty() || coarseSeeds.empty()) throw std::invalid_argument("no seeds");
  if (!(floor > 0)) throw std::invalid_argument("the covariance floor must be > 0");
  std::vector<SeedGaussian> current = models;
  SeedGaussian global;
  size_t previous = 0, seedRegion = 0;
  std::vector<size_t> finalRegion;
  int refits = 0;
  for (int it = 0; it <= std::max(1, params.iterations); ++it) {
    const auto region = connectedRegion(coarse, coarseSeeds, current, params.threshold);
    if (it == 0) seedRegion = region.size();
    finalRegion = region;
    // The last pass only measures the region of the last fit.
    if (it == std::max(1, params.iterations)) break;
    if (it > 0 && double(region.size()) < 1.01 * double(previous)) break;
    previous = region.size();
    const auto m = robustLocationScale(coarse.mean, region);
    const auto s = robustLocationScale(coarse.stddev, region);
    const double c00 = std::pow(params.spreadScale * m[1], 2) + floor;
    double c11 = std::pow(params.spreadScale * s[1], 2) + floor;
    if (params.textureFromSeeds) {
      double widest = floor;
      for (const auto& sm : models) widest = std::max(widest, sm.covariance[3]);
      c11 = std::min(c11, widest);
    }
    global.mean = {m[0], s[0]};
    global.covariance = {c00, 0, 0, c11};
    global.determinant = c00 * c11;
    global.inverse = {1 / c00, 0, 0, 1 / c11};
    current = models;
    current.push_back(global);
    ++refits;
  }
  if (info) {
    info->refits = refits;
    info->seedRegionSamples = seedRegion;
    info->regionSamples = finalRegion.size();
    const auto m = robustLocationScale(coarse.mean, finalRegion);
    info->regionMeanMedian = m[0];
    info->regionMeanSpread = m[1];
  }
  return global;
}

double regionMeanDeviationFloor(double seedMean, const AdaptiveModelInfo& region, double k, double reach) {
  const double full = k * region.regionMeanSpread;
  if (!(reach > 0)) return full;
  return std::max(0.0, full - std::fabs(seedMean - region.regionMeanMedian) / reach);
}

} // namespace hepatica
