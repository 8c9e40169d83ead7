#pragma once
// Fixed body frame of the phantom, shared by the liver and the other organs.
// LPS mm: x to the patient's left, y posterior, z superior; x = 0 is the
// midline, y = 0 the centre of the trunk, z = 0 about the liver's centre.
#include <algorithm>
#include <cmath>

#include "phantom/Implicit.h"

namespace hepatica::phantom::layout {

/// Half-widths of an elliptic trunk cross-section; the posterior half is
/// flatter than the anterior one (patient lying on the table).
struct Outline {
  double a, bAnt, bPost;
  Outline inset(double lateral, double anterior, double posterior) const {
    return {a - lateral, bAnt - anterior, bPost - posterior};
  }
};

/// Skin outline: slowly varying with z (wider at the lower ribs).
Outline bodyOutline(double z);
inline Outline fatInner(double z) { return bodyOutline(z).inset(20, 24, 16); }
inline Outline muscleInner(double z) { return bodyOutline(z).inset(32, 35, 30); }

/// Signed in-plane distance to an outline (negative inside).
inline double outlineDistance(double x, double y, const Outline& o) {
  return ellipseDistance(x, y, o.a, y < 0 ? o.bAnt : o.bPost);
}

/// Height of the diaphragm's upper surface: two domes (the right one higher)
/// meeting at the central tendon under the heart; they fall off steeply
/// towards the sides and the back to form the costophrenic recesses.
inline double domeHeight(double x, double y) {
  const double right = 74.0 - ((x + 52) * (x + 52) + 0.9 * (y - 8) * (y - 8)) / 130.0;
  const double left = 62.0 - ((x - 58) * (x - 58) + 0.9 * (y - 8) * (y - 8)) / 120.0;
  return std::max(right, left);
}

/// Signed distance-like value to the dome surface, negative below it.
inline double belowDome(const Vec3& p, double offset = 0.0) {
  const double e = 0.5;
  const double gx = (domeHeight(p[0] + e, p[1]) - domeHeight(p[0] - e, p[1])) / (2 * e);
  const double gy = (domeHeight(p[0], p[1] + e) - domeHeight(p[0], p[1] - e)) / (2 * e);
  return (p[2] - domeHeight(p[0], p[1]) + offset) / std::sqrt(1 + gx * gx + gy * gy);
}

/// The abdominal/thoracic cavity (inside the wall muscles).
inline double cavityDistance(const Vec3& p) { return outlineDistance(p[0], p[1], muscleInner(p[2])); }

constexpr double kDiaphragmThickness = 5.0;

/// Where an arbitrary liver mesh is fitted (the procedural liver's box).
inline Box liverTargetBox() { return {{-112, -74, -82}, {54, 48, 68}}; }

} // namespace hepatica::phantom::layout
