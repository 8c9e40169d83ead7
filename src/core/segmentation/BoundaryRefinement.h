#pragma once
// Stage 5b (our addition, not in the paper): refinement of the liver
// boundary by a 3D graph cut in a narrow band around it, on the CT itself.
// The main cut works on the MRL of a window-based probability, whose border
// is only as sharp as the 9x9 window; here each voxel is judged by its own
// (lightly smoothed) CT number against the liver's statistics measured in
// the segmentation's interior:
//   D_liver(p) = min((S_p - mu)^2 / (2 s^2), cap),  D_bg(p) = t^2 / 2
// (or the two-sided local model of RefinementParameters::twoSided)
//   B(p, q)    = beta exp(-(S_p - S_q)^2 / (2 (k s)^2)) / ||p - q||
// S = in-plane Gaussian-smoothed CT, mu / s = median / MAD-sigma of S over
// the interior. Voxels outside the band keep their label (terminal links).
#include "segmentation/Volume.h"
#include "util/Progress.h"

namespace hepatica {

struct RefinementParameters {
  bool enabled = false;
  double bandInsideMM = 3.0;   ///< the band reaches this far into the mask
  double bandOutsideMM = 1.5;  ///< and this far out of it
  double smoothingMM = 1.0;    ///< in-plane Gaussian sigma of S (0 = none)
  double outlierSigma = 2.5;   ///< t: |S - mu| > t s favours background
  double beta = 1.0;           ///< boundary weight
  double edgeScale = 2.0;      ///< k
  double interiorMM = 5.0;     ///< statistics from voxels this deep (in-plane)
  /// Two-sided model (our addition, second session): a band voxel is
  /// compared with the *local* liver level L (mean S of the liver-like mask
  /// voxels, |S - mu| <= t s, within localRadiusMM in-plane) and the local
  /// foreign level O (mean S of the voxels with |S - mu| > t s within the
  /// same box): D_liver = (S - L)^2 / 2s^2, D_bg = (S - O)^2 / 2s^2, so a
  /// partial-volume voxel goes to the level it is nearer to, whatever the
  /// neighbour's CT number. Without foreign voxels nearby, D_bg = t^2 / 2.
  bool twoSided = false;
  double localRadiusMM = 5.0;
  /// Session 4 (two-sided only): the foreign voxels form three classes -
  /// above the liver, soft tissue below it, fat / air below fatHU - and a
  /// band voxel is compared with the nearest class present. One class mixes
  /// a muscle rim (50 HU) with the fat behind it into a level far below the
  /// muscle, the liver's level is nearer, and the rim stays liver. Cost: the
  /// partial-volume ramp of a liver / fat border forms a "soft" class of its
  /// own and pulls that border inward (docs/segmentation.md, fifth round B).
  bool splitForeign = false;
  double fatHU = -30.0;
  /// Session 6: voxels of the graph-cut result that the post-processing
  /// erased (a piece cut off at a neck) never join: the band would otherwise
  /// grow them back, the spleen most of all (same CT number as the liver).
  /// Needs the graph-cut mask (refineBoundary's `graphCut`).
  bool keepErasedOut = false;
  /// Session 6 (0 = off): at the band voxels S is smoothed only over the
  /// in-plane neighbours whose raw CT lies within edgeStopSigma raw-noise
  /// sigmas (MAD over the interior) of the voxel's own, so a liver voxel next
  /// to fat keeps the liver's level instead of a value between the two.
  double edgeStopSigma = 0.0;
  /// Session 7 (0 = off; > 0 needs the graph-cut mask): the piece-level form
  /// of keepErasedOut. A 6-connected piece of the graph-cut result that the
  /// post-processing erased stays out only when its median S lies more than
  /// this (HU) above the liver's level mu: the spleen (a few HU brighter) is
  /// not grown back, a cut-off lobe (at or below the liver's level) may be.
  /// Off in best(): the DICOM series' erased liver pieces lie +6.8..+7.7 HU
  /// above mu, the phantom spleen pieces only +2.3..+5.4 (docs: eighth round B).
  double erasedBrighterHU = 0.0;
  /// Session 7 (two-sided only, 0 = off): the liver-like class |S - mu| <= t s
  /// is at most this wide (HU) on either side. s grows with the noise (15.6 HU
  /// on the 30 HU phantoms), so t s reached 39 HU and the stomach wall (-28)
  /// and muscle (-50) counted as liver-like instead of forming foreign classes.
  /// Off in best(): 20 HU helps 18 / 27 phantoms, none worse, but on the DICOM
  /// series s is the liver's own spread (enhancement) and its darker parts go
  /// (docs: eighth round B).
  double liverClassMaxHU = 0.0;
  /// Session 8 (0 = off; with liverClassMaxHU): the cap narrows only the
  /// noise part of s. The class is never narrower than t x the liver's own
  /// spread, the MAD-sigma over the interior of S smoothed in-plane within
  /// the mask over this many mm (the noise averages out, the tissue's
  /// variation stays): where s is mostly noise the cap applies, where s is
  /// the liver's own enhancement the class keeps t s.
  double liverClassTissueMM = 0.0;
  /// ... never narrower than this many of those tissue sigmas (with
  /// liverClassTissueMM): 3 keeps the DICOM series' class at t s (3 x 11.1 >
  /// 2.5 x 12.8 HU) and caps the 20-30 HU phantoms at 21-25 HU (docs: ninth round B).
  double liverClassTissueSigma = 3.0;
};

struct RefinementInfo {
  double mean = 0, sigma = 0;  ///< liver statistics of S
  size_t bandVoxels = 0;
  double tissueSigma = 0;      ///< spread of S smoothed over liverClassTissueMM (0 = not measured)
  double liverHalfWidth = 0;   ///< half-width of the two-sided model's liver-like class (HU)
};

/// In-plane Gaussian smoothing (separable, truncated at 3 sigma).
Volume<float> smoothInPlane(const Volume<float>& v, double sigmaMM, int threads = 2);

/// Refines `mask` (same grid as `ct`) in place. `graphCut` (same grid, or
/// null) is the main cut's result before the post-processing (keepErasedOut).
/// Cancellable during the max-flow too (runAbandonable); `mask` is left as it
/// was when Cancelled is thrown.
void refineBoundary(const Volume<float>& ct, Mask& mask, const RefinementParameters& p, int threads = 2,
                    RefinementInfo* info = nullptr, const Mask* graphCut = nullptr,
                    Progress& progress = noProgress());

} // namespace hepatica
