#pragma once
// Refinement of a projected curve on the liver it was projected onto, by a
// per-vertex likelihood of the curve (CurveLikelihood.h): the cheapest edge
// path between the curve's ends, each edge costing its length times
// (epsilon + 1 - p), p the mean likelihood of its two vertices, inside a
// corridor around the projected curve. The projection lands displaced as a
// whole by about 2 cm on real livers (docs/resection.md), so the corridor is
// that wide; the ends may move, within `endRadius`, to the most likely vertex
// (not towards each other: `keepSpan`).
// Nothing of the liver's own annotation is used: only its surface and a
// model learned on other livers.
#include <vector>

#include <Eigen/Dense>

#include "mapping/TriMesh.h"
#include "scene/ImageGeometry.h"

namespace hepatica {

struct CurveRefinementOptions {
  double corridorRadius = 25.0; ///< mm around the projected curve the path may use
  double epsilon = 0.1;         ///< cost floor per mm where p = 1 (keeps the path from wandering for free)
  /// mm the ends may move towards the most likely vertex (0: kept). 20 with keepSpan: on 60 real pairs (seed 2)
  /// the ligament median 19.6 -> 15.1 mm against ends kept, its length kept (docs/resection.md).
  double endRadius = 20.0;
  /// With endRadius: an end may not move closer to the other end's projected position than it was (both ends
  /// drawn to one likely spot shrink the curve: to 0.59 of the ligament's length at 20 mm without it).
  bool keepSpan = true;
  double spacing = 1.0;         ///< mm between the output's points (as the projected curves)
  /// mm: > 0 first moves the projected curve as a whole, by the translation within this radius under which its
  /// points (snapped to the surface) are likeliest; the path then runs around the moved curve. On real pairs the
  /// projected ligament is off by a whole-curve shift (median 24 mm) with its shape nearly right (about 6 mm left
  /// after the shift): docs/resection.md "Session 8".
  double shiftRadius = 0.0;
  double shiftStep = 2.5;       ///< mm between the translations tried (a grid in the ball of shiftRadius)
  /// Likelihood units subtracted per shiftRadius of translation (0: every translation in the ball is as plausible).
  double shiftPenalty = 0.0;
  /// 0 / 1: the curve's first / last point is an anchor (e.g. the ligament's lower end put on the umbilical notch,
  /// NotchAnchoredCurve.h) and does not move; 2: both ends are (the path then runs between two anchors through the
  /// likelihood's corridor); -1: none. An anchored curve is not shifted as a whole.
  int anchoredEnd = -1;
};

struct CurveRefinement {
  std::vector<Vec3> curve;
  double meanLikelihoodBefore = 0, meanLikelihoodAfter = 0; ///< at the vertices nearest the curve's points
  int corridorVertices = 0;
  double endShift[2] = {0, 0}; ///< mm each end moved
  Vec3 shift{0, 0, 0};         ///< the whole-curve translation chosen (shiftRadius > 0)
};

/// `likelihood`: one value in [0, 1] per mesh vertex. Throws
/// std::invalid_argument for a size mismatch, a curve of fewer than two
/// points, options out of range, or ends the corridor does not connect.
CurveRefinement refineCurve(const TriMesh& mesh, const Eigen::VectorXd& likelihood, const std::vector<Vec3>& projected,
                            const CurveRefinementOptions& options = {});

} // namespace hepatica
