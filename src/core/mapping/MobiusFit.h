#pragma once
// Least-squares Möbius transform w = (a z + b) / (c z + d) of the
// stereographic plane (projection from the north pole) that brings points
// onto targets on the unit sphere, minimising squared chord distances on
// the sphere (so points near infinity are handled like any other).
// Levenberg-Marquardt on the 8 real parameters, started from the weighted
// least-squares similarity z -> a z + b.
#include "mapping/MappingGeometry.h"

namespace hepatica {

struct MobiusTransform {
  Complex a = 1.0, b = 0.0, c = 0.0, d = 1.0;
  /// Image on the unit sphere of a planar point (robust where c z + d = 0).
  Eigen::Vector3d sphere(Complex z) const;
  Matrix3Xr sphere(const Eigen::VectorXcd& z) const;
  /// Largest and smallest local scale factor on the sphere over the points.
  std::pair<double, double> scaleRange(const Eigen::VectorXcd& z) const;
};

/// Weighted least-squares similarity (c = 0, d = 1).
MobiusTransform fitSimilarity(const Eigen::VectorXcd& z, const Eigen::VectorXcd& w);
/// Möbius fit of planar points z to unit vectors `targets`.
MobiusTransform fitMobius(const Eigen::VectorXcd& z, const Matrix3Xr& targets, const MobiusTransform& start,
                          int maxIterations = 100);
/// Sum of squared chord distances between m(z_i) and targets_i.
double mobiusCost(const MobiusTransform& m, const Eigen::VectorXcd& z, const Matrix3Xr& targets);

} // namespace hepatica
