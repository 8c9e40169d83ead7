#pragma once
// Ellipsoids (100 x 70 x 60 mm, LPS) with a groove of known depth along the
// plane x = g on their anterior face: a curve feature with a known answer
// for the curve likelihood and its refinement (core and CLI tests).
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/mapping/MappingTestMeshes.h"
#include "scene/ImageGeometry.h"

namespace hepatica::test {

inline constexpr double kA = 100, kB = 70, kC = 60, kDepth = 6, kWidth = 5;

/// Unit outward normal of the ellipsoid at p.
inline Eigen::RowVector3d normalAt(const Eigen::RowVector3d& p) {
  return Eigen::RowVector3d(p[0] / (kA * kA), p[1] / (kB * kB), p[2] / (kC * kC)).normalized();
}

/// Depth of the groove at an ellipsoid point: full on the anterior face (y < -20 mm), fading to 0 at y = 0.
inline double grooveDepth(const Eigen::RowVector3d& p, double g) {
  const double fade = std::clamp(-p[1] / 20.0, 0.0, 1.0);
  return kDepth * fade * std::exp(-0.5 * std::pow((p[0] - g) / kWidth, 2));
}

struct Grooved {
  TriMesh mesh;
  std::vector<Vec3> groove; // its bottom line, ~1 mm apart
};

/// An ellipsoid (100 x 70 x 60 mm) with a groove along the plane x = g on its anterior face.
inline Grooved groovedEllipsoid(double g) {
  Grooved out{ellipsoid(25, kA, kB, kC), {}};
  for (Eigen::Index i = 0; i < out.mesh.V.rows(); ++i) {
    const Eigen::RowVector3d p = out.mesh.V.row(i);
    out.mesh.V.row(i) = p - grooveDepth(p, g) * normalAt(p);
  }
  const double s = std::sqrt(1 - (g / kA) * (g / kA));
  for (double t = -1.0; t <= 1.0 + 1e-9; t += 1.0 / 60) { // about 1 mm apart
    const Eigen::RowVector3d p(g, -kB * s * std::cos(t), kC * s * std::sin(t));
    const Eigen::RowVector3d q = p - grooveDepth(p, g) * normalAt(p);
    out.groove.push_back({q[0], q[1], q[2]});
  }
  return out;
}

inline std::vector<Vec3> shifted(std::vector<Vec3> c, double dx) {
  for (Vec3& p : c) p[0] += dx;
  return c;
}

} // namespace hepatica::test
