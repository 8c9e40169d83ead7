#pragma once
// Window compensation (ours, not in the paper): the N x N window of the seed
// model gives a voxel whose window straddles the liver border a foreign mean,
// so the raw probability stops about N/2 voxels inside the liver (and around
// every vessel). An in-plane grey dilation by N/2 moves it back to the border,
// but where the raw map reaches closer than N/2 to the border it overshoots
// by a 1-3 voxel rim into the neighbour (muscle, stomach wall, IVC, kidney).
// The intensity gate keeps a voxel reached by the dilation only as far as its
// own small-window mean looks like the liver at the seeds.
#include <array>
#include <vector>

#include "segmentation/Volume.h"

namespace hepatica {

struct WindowCompensationParameters {
  /// <= 0: plain grey dilation (the second round). > 0: the dilated value is
  /// multiplied by exp(-d^2/2) with d = (m_q - m_seed) / (gateSigmas s_seed),
  /// m_q the gateWindow x gateWindow in-plane mean at q, m_seed and s_seed
  /// the mean and deviation of those means over the seed patch (best of the seeds).
  double gateSigmas = 0;
  int gateWindow = 3;
};

/// Mean and standard deviation of the gateWindow-means over the patch x patch
/// square around a seed (on the seed's slice).
struct IntensityGate {
  double mean = 0, sd = 1;
  double weight(double m, double sigmas) const;  ///< exp(-d^2/2), d = (m - mean) / (sigmas sd)
};
IntensityGate fitIntensityGate(const Volume<float>& ct, const std::array<int, 3>& seed, int patch, int gateWindow);

/// `prob` (the seed probability on the grid of `ct`) in place: the dilation by
/// `radius`, gated as above; voxels keep at least their own value.
void compensateWindow(Volume<float>& prob, const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                      int radius, int patch, const WindowCompensationParameters& params, int threads = 2);

} // namespace hepatica
