#pragma once
// FLASH: landmark-aligned spherical harmonic map (Choi, Lam & Lui 2015;
// the paper's eq. 13). Starting from the spherical conformal map f1 of the
// source and landmark targets on the target's sphere (f2(q_i)):
//  1. a rotation that puts the north pole away from every landmark (the
//     north triangle is pinned, so no landmark may need to move through it);
//  2. a least-squares Möbius transform (started from the reference's weighted
//     similarity z -> a z + b in the stereographic plane) that aligns the
//     landmarks as well as a conformal self-map of the sphere can;
//  3. the landmark-constrained harmonic map (L/4 + gamma I_lm) z = gamma
//     targets with the north triangle fixed (eq. 13 linearised);
//  4. while triangles are folded (|mu| >= 1): smooth mu, clip |mu| to 0.99,
//     linear Beltrami solve with the landmarks as hard constraints, blend the
//     two coefficients, solve again without them (bounded iterations);
//  5. exact landmark matching: a Beltrami solve with hard landmarks from the
//     current coefficient, kept only if it folds nothing;
//     steps 4-5 run on patches around the folds and the landmarks with the
//     rest of the harmonic map held (localRepair), on the whole sphere when
//     that does not succeed;
//  6. the north-pole conformality fix above the landmarks, kept only if it
//     folds nothing.
// When folds remain, the landmark flow on the sphere (LandmarkFlow.h) carries
// the landmarks to their targets, then a Beltrami relaxation with them held
// lowers its distortion. Where no fold-free map meets every landmark
// (closestFoldFree, the default), the fold-free map nearest the targets is
// returned with `warnings` naming the landmarks not met. A folded map is
// never returned silently: it throws (or, with requireBijective off,
// reports flippedTriangles > 0).
#include <array>
#include <string>
#include <vector>

#include "mapping/ConstrainedSystem.h"
#include "mapping/MapQuality.h"
#include "mapping/TriMesh.h"
#include "util/Progress.h"

namespace hepatica {

struct FlashOptions {
  double gamma = 10.0;          // landmark weight of eq. 13 (the reference demo's lambda)
  bool mobiusAlignment = true;  // step 2 with a full Möbius transform (else the reference's similarity)
  int maxIterations = 40;       // of the bijectivity loop
  double muBound = 0.99;        // |mu| clip in the loop
  bool exactLandmarks = true;   // step 5
  bool poleFix = true;          // step 6
  bool requireBijective = true; // throw std::runtime_error when folds remain
  SparseBackend backend = SparseBackend::Auto;
  /// The loop's Beltrami solves (steps 4-5, many with nearly equal
  /// matrices): conjugate gradients preconditioned by an earlier factor, to
  /// a relative residual of 1e-12 (docs/mapping.md: the same maps as direct
  /// solves); `enabled = false` factorises for every solve.
  FactorReuse factorReuse = FactorReuse{true, 1e-12, 40, 12};
  /// Steps 4-5 on patches around the folds and the landmarks, the rest of
  /// the map held (docs/mapping.md); the loop on the whole sphere when a
  /// patch would grow beyond half of it.
  bool localRepair = true;
  int patchRings = 4;              // first patch: the folds and this many rings of vertices around them
  double landmarkPatchRadius = 3.0; // disk around a landmark, in units of the distance it still has to move
  /// A patch's loop gives up when this many iterations bring no fewer folds
  /// than its best (a patch too small for its folds; the next one is twice
  /// as wide). Off (0: never): at 15 it saves ~0.1 s on the slow 50k pairs
  /// but changes the generated 10k map (docs/mapping.md "Session 9").
  int patchStallIterations = 0;
  /// When the local repair does not succeed on a mesh of more than
  /// 2 x coarseVertices vertices: steps 4-5 on a coarser triangulation of the
  /// same sphere (CoarseSphereMesh.h: an even spread of at most coarseVertices
  /// of its vertices, landmarks and pinned vertices among them), that map
  /// interpolated at every vertex and its remaining folds repaired locally;
  /// the whole-sphere loop only when this does not succeed (docs/mapping.md
  /// "Session 8"). Maps the local repair makes are not affected.
  bool coarseToFine = true;
  int coarseVertices = 12000;
  /// Where coarse-to-fine runs: a patch of the local repair with more
  /// vertices than this hands the repair to it (such patches cost about as
  /// much as the coarse problem and grow with the mesh: docs/mapping.md
  /// "Session 9"); the local repair resumes without the limit when the
  /// coarse repair does not succeed. 0: no limit.
  int coarsePatchLimit = 4000;
  /// Coarse-to-fine before the local repair instead of after it (for
  /// comparing the two; off: the local repair's maps, closer to eq. 13's
  /// minimiser outside the patches, are kept wherever it succeeds).
  bool coarseFirst = false;
  /// When the local (and coarse-to-fine) repair does not succeed and
  /// landmark triangles lie in opposite order on the two spheres
  /// (FlashResult::crossedTriangles), no whole-sphere loop (it failed on
  /// every such real pair measured, and cost most of the time): the
  /// landmark flow next. Off: the loop first, as before session 10
  /// (docs/mapping.md "Session 10").
  bool crossedToFlow = true;
  /// The landmark flow on the sphere (LandmarkFlow.h) runs when the loop
  /// leaves folds; with this also when it leaves a bijective map whose
  /// landmarks it could not make exact (off: such maps are returned with
  /// soft landmarks as before; docs/mapping.md "Session 5: FLASH robustness").
  bool flowSoftLandmarks = false;
  /// gamma is a soft weight (eq. 13): where the landmarks cannot all be met
  /// without folding (e.g. landmark triangles in opposite order on the two
  /// spheres), return the fold-free map that comes closest - the landmark
  /// flow with the landmarks it is blocked at released, else the aligned
  /// conformal map - with `FlashResult::warnings` naming the landmarks not
  /// met. Off: such maps throw FoldedMapError (requireBijective).
  bool closestFoldFree = true;
  /// With closestFoldFree, before the closest flow is returned: when landmark
  /// triangles lie in opposite order on the two spheres, the fewest landmarks
  /// that remove every such triangle are left out and FLASH runs on the
  /// rest; its map is returned when it is fold-free, meets every kept
  /// landmark and leaves fewer landmarks unmet than the closest flow
  /// (`FlashResult::leftOutLandmarks`, named in the warning).
  bool leaveOutCrossed = true;
  /// After the landmark flow: Beltrami relaxation with the landmarks held
  /// (BeltramiRelaxation.h), kept when fold-free and lower in angle distortion.
  bool relaxFlow = true;
};

/// A landmark the returned map does not meet (farther than 1 % of the mean edge).
struct UnmetLandmark {
  int index = 0;         // position in the landmark list (0-based)
  double distance = 0.0; // chord distance to its target on the unit sphere
};

struct FlashResult {
  Matrix3Xr sphere;               // source vertices on the target's sphere
  LandmarkMismatch before;        // conformal map, no alignment
  LandmarkMismatch afterSimilarity; // after the Möbius/similarity alignment (step 2)
  LandmarkMismatch after;
  int initialOverlaps = 0;        // folded triangles after the harmonic solve
  int iterations = 0;             // of the bijectivity loop
  int flippedTriangles = 0;
  bool exactLandmarks = false;    // step 5 was kept
  bool poleFixApplied = false;
  int patches = 0;                // local systems solved by the local repair (0: the whole-sphere loop)
  int largestPatch = 0;           // free vertices of the largest
  int coarseVertices = 0;         // of the coarse-to-fine repair (0: not run)
  int flowSteps = 0;              // of the landmark flow, the last resort (0: not needed)
  int flowReleased = 0;           // landmarks the flow was blocked at and left short (closestFoldFree)
  bool closestFoldFree = false;   // the landmarks could not all be met without folding: the closest fold-free map
  std::vector<int> leftOutLandmarks; // positions (0-based) FLASH left out to meet the others (leaveOutCrossed)
  std::vector<UnmetLandmark> unmetLandmarks;
  std::vector<std::array<int, 3>> crossedTriangles; // landmark triangles turned over on the target (1-based positions)
  double relaxedAngleBefore = 0.0, relaxedAngleAfter = 0.0; // mean angle distortion (deg) around the relaxation; 0: not run
  /// The step that made the returned map (for reports): "local repair",
  /// "coarse-to-fine", "local repair over the patch limit", "whole-sphere
  /// loop", "landmark flow", "closest flow" (closestFoldFree, landmarks
  /// released), "aligned conformal map" (nothing better was fold-free),
  /// "leave-out, then <the run without them>", or "none" (the map folds).
  std::string repair;
  std::vector<std::string> warnings; // for the user: landmarks not met, how far, and why
  std::vector<std::string> notes;
  double seconds = 0.0;
  SolveStats solves;              // of every sparse system FLASH solved
  std::vector<std::pair<std::string, double>> stageCpuSeconds; // CPU time of the calling thread per step
};

/// `sourceSphere`: the spherical conformal map of `source`; `landmarks`:
/// source vertex indices; `targets`: their positions on the unit sphere (one
/// row per landmark). Throws std::invalid_argument for fewer than 3
/// landmarks, mismatched counts, repeated or out-of-range vertices.
FlashResult flashMap(const TriMesh& source, const Matrix3Xr& sourceSphere, const std::vector<int>& landmarks,
                     const Matrix3Xr& targets, const FlashOptions& options = {}, Progress& progress = noProgress());

} // namespace hepatica
