#pragma once
// Stage 2 (paper §2.2-2.3, eq. 2-4): multi-slice relaxation labeling of the
// two classes liver / background. With Pr(liver) = p and Pr(bg) = 1 - p and
// compatibilities r = +1 (same class) / -1 (other class), the support of eq. 3
// reduces to S(liver) = sum_q w_pq (2 p_q - 1) = -S(bg), and eq. 2 to
//   p' = p (1 + S) / (p (1 + S) + (1 - p) (1 - S)).
// The 26 neighbours are weighted by the inverse physical distance (eq. 4,
// with the voxel spacing), normalised to sum 1 (a precomputed table).
#include <array>

#include "segmentation/Volume.h"
#include "util/Progress.h"

namespace hepatica {

struct MRLParameters {
  int iterations = 5;
};

/// The 27 weights w[dz+1][dy+1][dx+1] (centre 0) of eq. 4, normalised to sum 1.
std::array<float, 27> mrlWeights(const std::array<double, 3>& spacing);

/// Relaxes the liver probability `p` (values in [0, 1]). Neighbours outside
/// the volume are taken from the nearest border voxel (replicate), so a
/// volume of interest cut from a larger image behaves like its interior.
/// Deterministic for any thread count (double-buffered Jacobi updates).
/// Reports per slice and iteration; Cancelled stops it within one slice per thread.
/// `p` is taken by value: a caller that no longer needs its map moves it in
/// and saves a volume-sized copy (the result reuses its memory).
Volume<float> relaxationLabeling(Volume<float> p, const MRLParameters& params, int threads = 2,
                                 Progress& progress = noProgress());

} // namespace hepatica
