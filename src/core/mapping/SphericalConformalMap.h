#pragma once
// Spherical conformal parameterisation of a closed genus-0 triangle mesh
// (Choi, Lam & Lui 2015, "FLASH" §3): puncture the most regular triangle,
// harmonic map of the rest to the plane (cotangent Laplacian, one sparse
// Cholesky solve), inverse stereographic projection, pole balancing, and
// the linear-Beltrami fix of the distortion at the puncture. Optionally an
// area-balancing Möbius normalisation (MobiusNormalization.h).
#include <string>
#include <vector>

#include "mapping/ConstrainedSystem.h"
#include "mapping/TriMesh.h"
#include "util/Progress.h"

namespace hepatica {

struct SphericalConformalOptions {
  int punctureFace = -1;            // -1: the most regular triangle
  double poleFixFraction = 0.1;     // share of the vertices (southernmost) held fixed in the pole fix
  bool poleFix = true;              // the Beltrami fix of the puncture's distortion
  bool areaNormalization = false;   // Möbius normalisation towards relative surface areas
  bool requireBijective = true;     // throw when the result has flipped triangles
  // Where the cotangent harmonic map folds (edges whose opposite angles sum
  // beyond pi have negative weights: sharp creases), redo it with every
  // edge weight raised to at least minEdgeWeight, a positive-weight (Tutte)
  // embedding; kept when it folds fewer triangles. Maps that do not fold
  // are not touched (docs/surface.md, "Session 9").
  bool positiveWeightRetry = true;
  double minEdgeWeight = 0.2;       // of cot(alpha) + cot(beta); 1.15 for equilateral triangles
  // CholmodTwoThreads splits each system over two threads: it pays only with
  // a free second core (docs/mapping.md, "Session 4"), so not the default.
  SparseBackend backend = SparseBackend::Auto;
};

struct SphericalConformalResult {
  Matrix3Xr sphere;                 // unit vectors, one per vertex, same order as the mesh
  int punctureFace = -1;
  int flippedTriangles = 0;         // orientation on the sphere differs from the surface's
  int poleFixFixedVertices = 0;     // 0 when the pole fix was skipped or reverted
  int harmonicFlips = 0;            // folded triangles of the cotangent harmonic map (before any retry)
  int raisedEdgeWeights = 0;        // edges whose weight the positive-weight retry raised (0: no retry kept)
  double orientation = 1.0;         // +1 outward-oriented input, -1 inward
  std::vector<std::string> notes;   // what fell back or was reverted, for the user
  double seconds = 0.0;
  std::vector<std::pair<std::string, double>> stageSeconds; // for the benchmark and docs
};

/// Throws std::invalid_argument when the mesh is not one closed genus-0
/// manifold (message names the defect) or has degenerate geometry, and
/// std::runtime_error when the result is folded and requireBijective is set.
SphericalConformalResult sphericalConformalMap(const TriMesh& mesh, const SphericalConformalOptions& options = {},
                                               Progress& progress = noProgress());

/// The triangle whose edge lengths are closest to equilateral
/// (min sum |e_i / (e_1 + e_2 + e_3) - 1/3|).
int mostRegularFace(const TriMesh& mesh);

/// The Beltrami fix: hold the `fixedCount` southernmost vertices, make the
/// map conformal to the surface elsewhere (south-pole projection). Returns
/// the new sphere, or an empty matrix when the solve degenerated.
Matrix3Xr fixNorthDistortion(const TriMesh& mesh, const Matrix3Xr& sphere, const std::vector<int>& fixed,
                             SparseBackend backend);

/// The same on a KeepAllVertices system of the mesh (its constrained set
/// becomes `fixed`): the conformal map's pole fix reuses the harmonic map's.
Matrix3Xr fixNorthDistortion(const TriMesh& mesh, const Matrix3Xr& sphere, const std::vector<int>& fixed,
                             ConstrainedSystem& system);

/// The `count` vertices with the smallest z on the sphere.
std::vector<int> southernmostVertices(const Matrix3Xr& sphere, int count);

} // namespace hepatica
