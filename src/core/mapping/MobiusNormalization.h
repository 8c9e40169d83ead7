#pragma once
// Area-balancing Möbius normalisation of a spherical map. Conformal maps of
// the sphere onto itself form the Möbius group; modulo rotations (which do
// not change areas) it is the 3-parameter family
//   m_c(x) = c + (1 - |c|^2) (x + c) / |x + c|^2,   |c| < 1,
// each a bijection of the sphere. The normalisation picks c (Nelder-Mead)
// that minimises the area-weighted squared log ratio between each face's
// share of the sphere's area and its share of the surface's area, which
// relieves the crowding a conformal map leaves at elongated ends.
#include "mapping/TriMesh.h"

namespace hepatica {

struct MobiusNormalizationResult {
  Eigen::Vector3d center = Eigen::Vector3d::Zero(); // the c applied
  double costBefore = 0.0, costAfter = 0.0;          // area-weighted mean squared log ratio
  int evaluations = 0;
};

/// m_c applied to unit vectors.
Matrix3Xr mobiusBoost(const Matrix3Xr& S, const Eigen::Vector3d& c);

/// Area-weighted mean squared log(sphere share / surface share) of the faces.
double areaDistortionCost(const Matrix3Xr& S, const TriMesh& mesh);

/// Replaces `sphere` by m_c(sphere) for the optimal c; keeps it unchanged
/// when no c improves the cost.
MobiusNormalizationResult normalizeAreaMobius(Matrix3Xr& sphere, const TriMesh& mesh, int maxEvaluations = 300);

} // namespace hepatica
