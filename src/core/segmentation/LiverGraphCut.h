#pragma once
// Stage 4 (paper §2.5, eq. 9-11): binary graph cut
//   E = alpha sum_p R(l_p) + (1 - alpha) sum_{p,q} B(p,q) [l_p != l_q]
//   R(liver) = 1 - Pr_p,  R(background) = Pr_p     (Pr from the MRL)
//   B(p,q)   = exp(-F |I_p - I_q|^2 / (2 delta^2)) / ||p - q||,  F = max(g_p, g_q)
// minimised with Boykov-Kolmogorov max-flow (libmaxflow). Seeds are hard
// liver constraints. ||p - q|| is the physical distance divided by the
// smallest voxel spacing (so in-plane 4-neighbours are at distance 1 as in
// the paper's pixel units, and thick slices get proportionally weaker links).
#include <array>
#include <vector>

#include "segmentation/Volume.h"
#include "util/Progress.h"

namespace hepatica {

enum class GraphCutMode {
  Slice2D,  ///< the paper: one graph per slice, 4- or 8-neighbourhood
  Volume3D, ///< one graph over the volume of interest, 6-, 18- or 26-neighbourhood
};

struct GraphCutParameters {
  GraphCutMode mode = GraphCutMode::Slice2D;
  int neighbourhood = 8;      ///< 2D: 4 or 8; 3D: 6, 18 or 26
  double alpha = 0.6;
  double noiseSigma = 0;      ///< delta in HU; <= 0: estimated (estimateNoiseSigma)
  bool useAnisotropy = true;  ///< F = max(g_p, g_q); false: F = 1 (plain contrast term)
  int seedRadius = 2;         ///< in-plane radius (voxels) of the hard liver disc at each seed
  /// Narrow band: only voxels within `bandRadius` voxels of an uncertain one
  /// (Pr in (bandLow, bandHigh) or a 0.5-threshold label change) become
  /// graph nodes; the rest keep their thresholded label and enter as
  /// terminal links. It bounds the memory of the 3D cut. bandRadius < 0: all voxels.
  int bandRadius = -1;
  float bandLow = 0.02f, bandHigh = 0.98f;
};

/// Robust noise standard deviation (HU): the median absolute response of
/// the 3x3 Laplacian-difference kernel [1 -2 1; -2 4 -2; 1 -2 1] (Immerkaer)
/// over voxels with weight > 0.5 (e.g. the liver probability), scaled to a
/// Gaussian sigma: sigma = 1.4826 median|L| / 6 (||kernel||_2 = 6). The
/// median ignores edges and vessels that bias Immerkaer's mean. Returns 0
/// when there is no such voxel.
double estimateNoiseSigma(const Volume<float>& ct, const Volume<float>& weight, int threads = 2);

struct GraphCutInfo {
  double noiseSigma = 0;
  size_t nodes = 0;  ///< graph nodes (summed over slices in 2D)
  double flow = 0;
};

/// `ct`, `pr`, `g` (may be null: F = 1) share one grid (the volume of
/// interest); seeds are voxel indices on that grid. Returns the liver mask.
/// The 2D cut reports per slice (Cancelled stops it within one slice per
/// thread); the 3D cut per slice of its graph build and during its max-flow,
/// which it reports as "graph cut: max-flow" and runs abandonable
/// (util/AbandonableWork.h): Cancel returns at once, the flow ends on its own.
Mask liverGraphCut(const Volume<float>& ct, const Volume<float>& pr, const Volume<float>* g,
                   const std::vector<std::array<int, 3>>& seeds, const GraphCutParameters& params,
                   int threads = 2, GraphCutInfo* info = nullptr, Progress& progress = noProgress());

} // namespace hepatica
