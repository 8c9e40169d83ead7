#include "segmentation/WindowCompensation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "segmentation/SeedProbabilityModel.h"

namespace hepatica {

double IntensityGate::weight(double m, double sigmas) const {
  const double d = (m - mean) / (sigmas * sd);
  return std::exp(-0.5 * d * d);
}

IntensityGate fitIntensityGate(const Volume<float>& ct, const std::array<int, 3>& seed, int patch, int gateWindow) {
  if (!ct.contains(seed[0], seed[1], seed[2])) throw std::invalid_argument("seed outside the volume");
  std::vector<float> mean(ct.sliceSize()), sd(ct.sliceSize());
  localStatisticsSlice(ct.slice(seed[2]), ct.nx, ct.ny, gateWindow, mean.data(), sd.data());
  const int r = patch / 2;
  double s = 0, s2 = 0, n = 0;
  for (int y = std::max(0, seed[1] - r); y <= std::min(ct.ny - 1, seed[1] + r); ++y)
    for (int x = std::max(0, seed[0] - r); x <= std::min(ct.nx - 1, seed[0] + r); ++x) {
      const double v = mean[size_t(y) * ct.nx + x];
      s += v, s2 += v * v, n += 1;
    }
  IntensityGate g;
  g.mean = s / n;
  // A flat (noise-free) patch still needs a finite gate: 1 HU floor.
  g.sd = std::max(1.0, std::sqrt(std::max(0.0, (s2 - s * s / n) / std::max(1.0, n - 1))));
  return g;
}

void compensateWindow(Volume<float>& prob, const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                      int radius, int patch, const WindowCompensationParameters& params, int threads) {
  if (!prob.sameGrid(ct)) throw std::invalid_argument("window compensation: probability and CT grids differ");
  if (radius <= 0) return;
  if (params.gateSigmas <= 0) {
    dilateInPlane(prob, radius, threads);
    return;
  }
  if (params.gateWindow < 1 || params.gateWindow % 2 == 0)
    throw std::invalid_argument("windowCompensation.gateWindow must be odd and >= 1");
  std::vector<IntensityGate> gates;
  for (const auto& s : seeds) gates.push_back(fitIntensityGate(ct, s, patch, params.gateWindow));
  // The gate of a voxel is that of the most liver-like small window holding
  // it (the same argument as the dilation, at the gate's scale): a liver
  // voxel on the border has an all-liver window one voxel inside, a rim voxel
  // outside has none. Slice by slice (both dilations are in-plane), so no
  // volume-sized buffer is needed.
  parallelFor(0, ct.nz, threads, [&](int z) {
    const size_t n = ct.sliceSize();
    std::vector<float> mean(n), sd(n), gate(n), scratch;
    localStatisticsSlice(ct.slice(z), ct.nx, ct.ny, params.gateWindow, mean.data(), sd.data());
    for (size_t i = 0; i < n; ++i) {
      double w = 0;
      for (const auto& g : gates) w = std::max(w, g.weight(mean[i], params.gateSigmas));
      gate[i] = float(w);
    }
    dilateSliceInPlane(gate.data(), ct.nx, ct.ny, params.gateWindow / 2, scratch);
    float* pz = prob.slice(z);
    std::vector<float> dilated(pz, pz + n);
    dilateSliceInPlane(dilated.data(), ct.nx, ct.ny, radius, scratch);
    for (size_t i = 0; i < n; ++i) pz[i] = std::max(pz[i], dilated[i] * gate[i]);
  });
}

} // namespace hepatica
