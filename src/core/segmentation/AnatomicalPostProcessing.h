#pragma once
// Stage 5 (paper §2.6): anatomical constraints on the per-slice contours of a
// liver mask: bottleneck (narrow neck) removal (eq. 12), the inter-slice
// overlap constraint (§2.6.2), hole filling per slice and the largest 3D
// connected component.
#include <array>
#include <vector>

#include "segmentation/Volume.h"
#include "util/Progress.h"

namespace hepatica {

struct PostProcessingParameters {
  bool bottleneck = true;
  double bottleneckRatio = 0.6;     ///< T_b of eq. 12
  double outerAngleDeg = 135.0;     ///< T_c: vertices with a smaller object-side angle are no candidates
  /// Our addition (see docs/segmentation.md): both ends of a neck must be
  /// concave by at least this much (object-side angle > 180 + margin).
  /// Without it eq. 12 also cuts across the short axis of any elongated
  /// convex section (a 3:1 ellipse has eps ~ 0.3). < 0 disables.
  double concavityMarginDeg = 10.0;
  /// Our addition: the part cut off (the smaller side) may hold at most this
  /// fraction of the contour's area, so a neck between two large liver parts
  /// (a lobe) is never taken for a nodule. 0.5 = no limit.
  double maxNoduleFraction = 0.3;
  double minArcPixels = 60.0;       ///< the pair must be this far apart along the contour
  double approxEpsilonPixels = 1.5; ///< approxPolyDP tolerance before the search
  int maxCutsPerContour = 4;
  bool interSlice = true;
  /// T_s = base - perMM (D - 1), D = slice distance in mm.
  double overlapBase = 0.8, overlapPerMM = 0.05;
  bool fillHoles = true;
  /// Holes larger than this (mm^2) stay open: the IVC enclosed by the liver
  /// in a few slices is not liver, while the vessels inside it are. 0 = fill all (the paper).
  double maxHoleAreaMM2 = 0;
  /// Our addition (IVC suppression): a hole of at least this area (mm^2)
  /// whose mean CT number exceeds the liver's median by openHoleContrastHU
  /// stays open. The IVC enclosed by the liver in a slice is such a hole
  /// (large, contrast-bright); tumours (dark) and the small intrahepatic
  /// vessels are filled. 0 = off (the paper). Needs the CT.
  double openHoleMinAreaMM2 = 0;
  double openHoleContrastHU = 40;
  bool largestComponent = true;
  /// Our addition: bottlenecks are cut slice by slice outward from the
  /// slice of largest area, and the side erased is the one the already
  /// processed neighbouring slice does not hold (overlap below
  /// consistencyOverlap); a neck whose both sides continue the neighbour is
  /// no nodule (a lobe). The start slice uses the paper's rule.
  bool sliceConsistency = false;
  double consistencyOverlap = 0.3;
  /// Our addition: after the per-slice cuts, a piece cut off on slice z comes
  /// back when the liver of slice z-1 or z+1 covers more than this fraction
  /// of it (repeated until stable): a lobe cut off on a run of slices returns
  /// from the first slice that kept it, while a neighbouring organ, cut off
  /// on every slice it touches, does not. 0 = off.
  double restoreOverlap = 0;
  /// A side of a neck that holds a seed is never cut off; this extends the
  /// seed to the slices within this distance (mm) where the mask holds the
  /// seed's (x, y): a seed clicked inside a lobe keeps that lobe nearby too.
  /// 0 = the seed's slice only; < 0 = seeds do not protect (the paper).
  double seedProtectionMM = -1;
  /// With the seeds' 3D region of the organ separation (liverRegion below):
  /// a cut is vetoed when more than this fraction of the side it would
  /// erase lies in that region (our addition; > 1 = the region never vetoes).
  double regionProtectFraction = 0.5;
  /// Our addition: a cut is vetoed when the median CT numbers of its two
  /// sides near the neck (within sameTissueRadiusMM of the chord's middle)
  /// differ by less than this (HU): the same tissue on both sides is a lobe,
  /// not a neighbouring organ. 0 = off (the paper). Needs the CT.
  double sameTissueHU = 0;
  double sameTissueRadiusMM = 20;
  /// Our addition: the inter-slice walk also starts at every seed's slice
  /// (from the component holding the seed), not only at the largest slice.
  bool interSliceFromSeeds = false;
  /// Our addition (docs: fifth round A): after the per-slice cuts, a 3D piece
  /// they erased whose two Otsu classes of CT number (smoothed within the
  /// mask, pieceSmoothingMM) are both brighter than the kept liver's median
  /// level by more than pieceContrastHU is a neighbouring organ (the spleen);
  /// the kept voxels within pieceReachMM that continue it nearer its level
  /// than the liver's go too (that organ on the slices where no neck was
  /// found). Darker pieces are left alone. 0 = off (the paper). Needs the CT.
  double pieceContrastHU = 0;
  double pieceSmoothingMM = 3;
  double pieceReachMM = 40;
  double pieceMinVolumeMM3 = 2000;
  /// Our addition (docs: seventh round A): a piece whose two Otsu classes lie
  /// more than this apart (HU) is no organ for pieceContrastHU (the liver
  /// brightened by its vessels' partial volume). 0 = no limit.
  double pieceMaxSpreadHU = 0;
  /// Our addition: the levels of pieceContrastHU ignore voxels whose CT
  /// number differs from the kept mask's median by more than this (HU):
  /// vessels, gas. 0 = all voxels count.
  double pieceWindowHU = 0;
  /// Our addition (docs: eighth round A): a piece is an organ for
  /// pieceContrastHU only when its centroid lies at least this far along the
  /// kept liver's extent from the patient's right to left (the 1st to 99th
  /// percentile of the LPS L coordinate: 0 = right end, 1 = left end). The
  /// spleen meets the liver at the left lobe's lateral end; an even, bright
  /// piece near the hilum is liver. 0 = off.
  double pieceMinLeftPosition = 0;
  /// Our addition (docs: eighth round A): where no neck was cut, the organ
  /// left no erased piece to start from. With pieceMinLeftPosition, the kept
  /// voxels beyond that position whose level exceeds the liver's by more than
  /// pieceContrastHU, a 6-connected part of at least this volume (mm^3), are
  /// such a piece too (same gates, same growth; the part goes with what the
  /// growth reaches). 0 = off.
  double leftCoreMinVolumeMM3 = 0;
  /// Such a kept part counts only when its median level exceeds that of the
  /// kept voxels within leftCoreRingMM around it by at least this (HU).
  double leftCoreEdgeHU = 0;
  double leftCoreRingMM = 10;
  /// Our addition (docs: ninth round A): such a kept part counts only when its
  /// centroid lies at least this far along the kept liver's anterior (0) to
  /// posterior (1) extent (1st to 99th percentile of the LPS P coordinate):
  /// the spleen lies posterior-lateral, the left lobe's bright tip anterior.
  /// 0 = off.
  double leftCoreMinPosteriorPosition = 0;
  /// Our addition (docs: sixth round A): a 3D piece the per-slice cuts erased
  /// that holds a part brighter than the kept liver's level by more than
  /// splitPieceHU (at least pieceMinVolumeMM3 of it: an organ such as the
  /// spleen) is split by CT level: its core voxels (the piece eroded in-plane
  /// by splitPieceErodeMM, CT smoothed within that core by splitPieceSmoothingMM)
  /// between splitPieceLowHU below and splitPieceHU above the liver's level
  /// that connect to the kept liver come back, with the piece's rim voxels
  /// nearest to them (a lobe cut off together with the organ it is pressed
  /// into). A piece without such a bright part stays erased. 0 = off. Needs the CT.
  double splitPieceHU = 0;
  double splitPieceLowHU = 8;
  double splitPieceErodeMM = 2;
  double splitPieceSmoothingMM = 5;
  /// The part given back must hold at least this fraction of the piece's
  /// core: a few voxels of an organ at the liver's level by noise, next to
  /// the liver, are no lobe.
  double splitPieceMinFraction = 0.15;
  /// Our addition (docs: tenth round A): the boundary refinement grows the
  /// pieces the post-processing erased back where they are liver-like, and
  /// the spleen is (108 HU against 100 +- 10 on the phantoms). A 6-connected
  /// piece of the graph cut that the post-processing erased (at least
  /// pieceMinVolumeMM3) whose median level (CT smoothed within the piece over
  /// pieceSmoothingMM) exceeds the kept liver's by more than this (HU), at
  /// guardMinLeftPosition or more along the kept liver's right-to-left extent
  /// and guardMinPosteriorPosition or more along its anterior-to-posterior
  /// extent, is an organ: it is erased again after the refinement. 0 = off.
  double guardOrganHU = 0;
  double guardMinLeftPosition = 0.75;
  double guardMinPosteriorPosition = 0.25;
  /// When > 0, only the voxels of such a piece whose level exceeds the kept
  /// liver's by more than this (HU) stay out: the liver the necks cut off
  /// together with the organ may come back. 0 = the whole piece stays out.
  double guardVoxelHU = 0;
  /// Our addition (docs: session 10, the kidney contact): the graph cut takes
  /// the kidney where it lies against the liver's inferior, posterior surface
  /// (cortex +55 HU, medulla +20 HU on the phantoms), and on the slices where
  /// the liver is small there is no neck to cut. A 6-connected part of the kept
  /// voxels whose level (CT smoothed within the mask, pieceSmoothingMM) exceeds
  /// the kept liver's by more than this (HU), of at least brightPartMinVolumeMM3,
  /// whose centroid lies at most brightPartMaxSuperiorPosition along the kept
  /// liver's inferior (0) to superior (1) extent and at least
  /// brightPartMinPosteriorPosition along its anterior-to-posterior extent, is
  /// erased. 0 = off. Needs the CT.
  double brightPartHU = 0;
  double brightPartMinVolumeMM3 = 2000;
  double brightPartMaxSuperiorPosition = 0.4;
  double brightPartMinPosteriorPosition = 0.5;
};

/// The patient-left (LPS +L) component of each voxel axis: row 0 of the
/// image's direction matrix. The default is an image whose axes are LPS.
using PatientAxis = std::array<double, 3>;
using LeftAxis = PatientAxis;
constexpr LeftAxis kIndexAxesLPS{1, 0, 0};
/// The patient-posterior (LPS +P) component of each voxel axis: row 1 of the
/// direction matrix.
using PosteriorAxis = PatientAxis;
constexpr PosteriorAxis kIndexAxesLPSPosterior{0, 1, 0};
/// The patient-superior (LPS +S) component of each voxel axis: row 2.
using SuperiorAxis = PatientAxis;
constexpr SuperiorAxis kIndexAxesLPSSuperior{0, 0, 1};

/// T_s for a slice distance D (mm), clamped to [0.05, 0.95].
double interSliceThreshold(const PostProcessingParameters& p, double sliceDistanceMM);

/// Finds the best bottleneck of a closed polygon (decimated contour): the pair
/// (i, j) with the smallest eps of eq. 12 among the candidates; false if none.
using Polygon = std::vector<std::array<int, 2>>;
bool findBottleneck(const Polygon& poly, const PostProcessingParameters& p, int& i, int& j,
                    double* eps = nullptr);

/// Bottleneck removal on one binary slice (nx*ny bytes, 0/1, in place):
/// every nodule beyond a neck (the smaller side of the cut) is erased.
/// Returns the number of cuts. With `previous` (the processed neighbouring
/// slice, same size) the side to erase is chosen by overlap with it.
/// With `protect` (same size) a side holding a protected pixel (a seed) is never erased.
/// With `ct` (the slice's CT, same size; pixelMM its in-plane spacing) the
/// sameTissueHU rule applies.
int removeBottlenecks(uint8_t* slice, int nx, int ny, const PostProcessingParameters& p,
                      const uint8_t* previous = nullptr, const uint8_t* protect = nullptr,
                      const float* ct = nullptr, double pixelMM = 1.0);

/// Fills the holes of every 8-connected component of a binary slice (in
/// place); with maxHolePixels > 0 only holes up to that many pixels. With
/// `ct` (the slice's CT), holes of at least openMinPixels whose mean CT
/// exceeds openAboveHU stay open.
void fillHolesSlice(uint8_t* slice, int nx, int ny, double maxHolePixels = 0, const float* ct = nullptr,
                    double openMinPixels = 0, double openAboveHU = 0);

/// §2.6.2 on a mask, in place: from the slice with the largest area walk up
/// and down; a slice component survives only if it overlaps a kept component
/// of the previous slice by more than T_s of the smaller of the two areas.
/// With `seeds` and interSliceFromSeeds, walks also start at the seeds'
/// components and the kept voxels are the union of all walks.
void interSliceConstraint(Mask& mask, const PostProcessingParameters& p,
                          const std::vector<std::array<int, 3>>* seeds = nullptr);

/// Keeps the largest 6-connected component (in place); returns its size.
size_t keepLargestComponent(Mask& mask);
/// The largest 6-connected component of a mask (all zero when it is empty).
Mask largestComponentOf(const Mask& mask);

/// The whole stage: bottlenecks and holes per slice, the inter-slice
/// constraint, the largest component. Slices run in parallel.
/// `ct` (same grid, may be null) is needed for openHoleMinAreaMM2.
/// `seeds` (voxel indices on the mask's grid, may be null) are never cut off.
/// `liverRegion` (same grid, may be null): the seeds' 3D region of the organ
/// separation; cuts that would erase mostly that region are vetoed.
/// Bottlenecks and holes report per slice (Cancelled stops them within one
/// slice per thread); the other steps check for cancellation in between.
/// `left`, `posterior`: the image's patient-left and -posterior axes (see LeftAxis).
void anatomicalPostProcessing(Mask& mask, const PostProcessingParameters& p, int threads = 2,
                              const Volume<float>* ct = nullptr,
                              const std::vector<std::array<int, 3>>* seeds = nullptr,
                              const Mask* liverRegion = nullptr, Progress& progress = noProgress(),
                              const LeftAxis& left = kIndexAxesLPS,
                              const PosteriorAxis& posterior = kIndexAxesLPSPosterior,
                              const SuperiorAxis& superior = kIndexAxesLPSSuperior);

/// The brightPartHU rule on the kept mask (in place); `ct` on the same grid.
void eraseBrightInferiorParts(Mask& mask, const Volume<float>& ct, const PostProcessingParameters& p,
                              const PosteriorAxis& posterior = kIndexAxesLPSPosterior,
                              const SuperiorAxis& superior = kIndexAxesLPSSuperior, int threads = 2);

/// Bottleneck removal over all slices (in parallel, or outward from the
/// seed slice of largest area with sliceConsistency); seeds are never cut off.
void removeBottlenecksVolume(Mask& mask, const PostProcessingParameters& p, int threads = 2,
                             const std::vector<std::array<int, 3>>* seeds = nullptr,
                             const Mask* liverRegion = nullptr, const Volume<float>* ct = nullptr,
                             Progress& progress = noProgress());

/// The restoration of restoreOverlap: `before` is the mask before the cuts.
void restoreConsistentPieces(Mask& mask, const Mask& before, double overlap);

/// The pieceContrastHU rule: `mask` is the result of the per-slice cuts,
/// `before` the mask they started from, `ct` on the same grid; `left` orients
/// pieceMinLeftPosition. The smoothing runs on `threads` (same result for any).
void reassessCutPieces(Mask& mask, const Mask& before, const Volume<float>& ct, const PostProcessingParameters& p,
                       const LeftAxis& left = kIndexAxesLPS,
                       const PosteriorAxis& posterior = kIndexAxesLPSPosterior, int threads = 2);

/// The splitPieceHU rule: `mask` is the result of the per-slice cuts,
/// `before` the mask they started from, `ct` on the same grid.
void splitCutPieces(Mask& mask, const Mask& before, const Volume<float>& ct, const PostProcessingParameters& p);

/// The guardOrganHU rule: the voxels of the organ pieces among what the
/// post-processing erased from `cut` (`kept` = its result), on the same grid
/// as `ct`; an empty mask when the rule is off or finds none. The smoothing
/// runs on `threads` (slices in parallel; the result does not depend on them).
Mask erasedOrganPieces(const Mask& cut, const Mask& kept, const Volume<float>& ct, const PostProcessingParameters& p,
                       const LeftAxis& left = kIndexAxesLPS,
                       const PosteriorAxis& posterior = kIndexAxesLPSPosterior, int threads = 2);

/// Erases the voxels of `organ` (same grid, or empty = nothing) from `mask`;
/// returns how many were erased.
size_t keepOrganOut(Mask& mask, const Mask& organ);

/// Median CT number over the mask (the liver level the hole rule compares with).
double medianInMask(const Volume<float>& ct, const Mask& mask);

/// Per-slice hole filling with the parameters' size and IVC rules.
void fillHolesVolume(Mask& mask, const PostProcessingParameters& p, int threads = 2, const Volume<float>* ct = nullptr,
                     Progress& progress = noProgress());

/// The paper's editing workflow: after the user erased e.g. the IVC on a few
/// slices, re-run the inter-slice constraint, hole filling and the largest
/// component (no bottleneck search: the user's cut is authoritative).
void reapplyAnatomicalConstraints(Mask& mask, const PostProcessingParameters& p, int threads = 2,
                                  const Volume<float>* ct = nullptr, Progress& progress = noProgress());

} // namespace hepatica
