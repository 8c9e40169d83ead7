#pragma once
// Geometry-driven refinement of a spherical correspondence, in the spirit of
// the cortical-folding registrations (FreeSurfer, Spherical Demons): once the
// source's sphere is aligned to the target's at the landmarks (FLASH), the
// source sphere is warped so that shape features of the source (depth below
// the convex hull, concavity at several radii) match the target's at the
// same sphere position.
//
// Per stage (one feature channel; channels ordered from heavily smoothed to
// unsmoothed) a demons iteration: every source vertex is located on the
// target's sphere, the target feature and its tangential gradient are read
// there, and the vertex is pushed along the gradient by
// (f_s - f_t) g / (|g|^2 + alpha_i^2 (f_s - f_t)^2), at most `maxStep` local
// sphere edge lengths (the conformal map shrinks some regions tenfold, so a
// global step would fold them). The update is smoothed over the source mesh
// (fluid regularisation) and clamped again; optionally the total
// displacement is smoothed too (diffusion). The landmarks are held where the
// input map put them by smooth Gaussian bumps on the sphere (soft
// constraints: FLASH with a soft weight has already balanced them against
// contradictory anchors). A step that folds a triangle is first frozen
// around the folded triangles (two rings), every third retry also halved,
// and rejected after `maxHalvings` halvings; the map returned is never
// folded (the input must not be). Each stage keeps its lowest-residual state.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mapping/TriMesh.h"
#include "util/Progress.h"

namespace hepatica {

/// Per-vertex shape features, one column per channel, each standardised to
/// zero mean and unit standard deviation over the vertices (two livers of
/// different size are compared by the shape of their features, not mm).
struct ShapeFeatures {
  Eigen::MatrixXd values;          ///< vertices x channels
  std::vector<std::string> names;  ///< "depth", "concavity@0.1" ...
};

struct ShapeFeatureOptions {
  bool hullDepth = true; ///< channel "depth": distance below the convex hull (the fissures, the gallbladder fossa)
  /// Channels "concavity@r": surfaceConcavity (landmarks/LandmarkProposal.h)
  /// at radius r times the bounding-box diagonal, coarse to fine.
  std::vector<double> concavityRadii = {0.1, 0.05, 0.025};
  /// Each channel is also given smoothed over the surface by these numbers
  /// of neighbour-averaging passes, coarsest first (name suffix "~passes"):
  /// heavily smoothed features have wide basins and are matched first.
  /// The channels are ordered by smoothing level, then as listed above.
  std::vector<int> smoothingPasses = {64, 16, 0};
};

/// Throws std::invalid_argument for a mesh without faces or options without a channel.
ShapeFeatures shapeFeatures(const TriMesh& mesh, const ShapeFeatureOptions& options = {});

/// Distance (mm) of every vertex below the convex hull of the mesh: min over
/// `directions` (Fibonacci-sphere) unit vectors d of max_j d.v_j - d.v_i,
/// never below the exact distance to the hull from inside and above it by
/// about the hull facet size times the direction spacing (sqrt(4 pi / n)):
/// ~0.5 mm on a 200 mm liver with the default 20,000 directions.
Eigen::VectorXd convexHullDepth(const Matrix3Xr& V, int directions = 20000);

struct FeatureRegistrationOptions {
  ShapeFeatureOptions features;
  int iterationsPerStage = 20;
  double maxStep = 1.0;          ///< per iteration, in edge lengths of the source sphere around each vertex
  int updateSmoothing = 16;      ///< neighbour-averaging passes over the update (fluid)
  int fieldSmoothing = 0;        ///< passes over the total displacement (diffusion; on the livers it folds the
                                 ///< sphere's shrunken regions and stalls the steps, so off by default)
  double landmarkWeight = 0.5;   ///< share of a landmark's drift from its input position undone per iteration (0: free)
  double landmarkRadius = 0.25;  ///< Gaussian bump width on the unit sphere (radians)
  int maxHalvings = 5;           ///< of a folding step before it is rejected
};

struct FeatureStage {
  std::string channel;
  double residualBefore = 0, residualAfter = 0; ///< RMS feature difference (standardised units)
  int iterations = 0, rejectedSteps = 0;
};

struct FeatureRegistrationResult {
  Matrix3Xr sphere;                 ///< refined source sphere (unit rows), fold-free
  std::vector<FeatureStage> stages;
  double meanDisplacement = 0;      ///< mean angle (radians) from the input sphere
  double maxDisplacement = 0;
  double landmarkMismatchBefore = 0, landmarkMismatchAfter = 0; ///< mean chord distance on the sphere
  double seconds = 0;
};

/// `sourceSphere`: the source's map already aligned to the target's
/// (`targetSphere`), fold-free; `sourceFeatures` / `targetFeatures` have the
/// same channels (shapeFeatures with the same options); `landmarks`: source
/// vertices with their `anchors` on the target's sphere (rows; may be empty).
/// Throws std::invalid_argument on size mismatches or a folded input map.
FeatureRegistrationResult refineByFeatures(const TriMesh& source, const Matrix3Xr& sourceSphere,
                                           const ShapeFeatures& sourceFeatures, const TriMesh& target,
                                           const Matrix3Xr& targetSphere, const ShapeFeatures& targetFeatures,
                                           const std::vector<int>& landmarks, const Matrix3Xr& anchors,
                                           const FeatureRegistrationOptions& options = {},
                                           Progress& progress = noProgress());

} // namespace hepatica
