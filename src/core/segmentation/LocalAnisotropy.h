#pragma once
// Stage 3 (paper §2.4, eq. 5-8): per-slice local orientation and anisotropy
// from the structure tensor J = sum_{N_p} [fx^2, fx fy; fx fy, fy^2]:
//   theta = atan2(2 J12, J11 - J22)/2 + pi/2   (the edge/isophote direction)
//   g     = ((J11 - J22)^2 + (2 J12)^2) / (J11 + J22)^2   in [0, 1]
//   c     = (1 - g) |grad f|^2,  s1 = r / (1 + c/lambda),  s2 = (1 - g) s1.
// g feeds the graph cut (eq. 11); theta, s1, s2 are for display and an
// optional structure-adaptive smoothing.
#include "segmentation/Volume.h"
#include "util/Progress.h"

namespace hepatica {

struct AnisotropyParameters {
  int window = 7;              ///< side of N_p (box window of the tensor sums), odd
  double kernelRadius = 3.0;   ///< r of eq. 8
  double lambda = 0.75;        ///< lambda of eq. 8
  /// Intensities are divided by this (HU) before c is computed, so that
  /// lambda = 0.75 acts on a unit contrast scale as in the paper (whose
  /// images are in [0, 1]); only s1/s2 depend on it.
  double intensityScale = 100.0;
  /// Below this tensor trace (HU^2/mm^2) a window counts as flat: g = 0.
  double flatTrace = 1e-6;
};

struct AnisotropyMaps {
  Volume<float> g;             ///< anisotropy, always computed
  Volume<float> theta, s1, s2; ///< only when requested (else empty)
};

/// Gradients are central differences in HU/mm (in-plane spacing), the
/// tensor is summed with an O(1) box filter. Border pixels replicate.
/// Reports per slice; Cancelled stops it within one slice per thread.
AnisotropyMaps localAnisotropy(const Volume<float>& ct, const AnisotropyParameters& params,
                               bool allMaps = false, int threads = 2, Progress& progress = noProgress());

} // namespace hepatica
