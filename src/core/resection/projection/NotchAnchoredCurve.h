#pragma once
// The falciform ligament placed by the anatomy it ends on: its inferior end is
// the umbilical notch, an indentation of the anterior/inferior ridge between
// the lobes. A projected ligament lands displaced as a whole (median 26 mm on
// 60 real pairs) while the projected ridge, refined by its own likelihood,
// comes within about 8 mm (docs/resection.md "Validation on real livers");
// so the notch is looked for on the refined ridge near where the projection
// put the ligament's lower end, and the projected ligament is moved as a
// whole to end there before its path is refined (CurveFeatureRefinement.h,
// `anchoredEnd`).
#include <vector>

#include "mapping/TriMesh.h"
#include "scene/ImageGeometry.h"

namespace hepatica {

struct NotchAnchorOptions {
  double searchRadius = 30.0; ///< mm around the projected lower end in which the notch is looked for on the ridge
  double window = 20.0;       ///< mm each side of a ridge point for its chord (ProposalOptions::notchWindow)
};

struct NotchAnchor {
  int vertex = -1;          ///< on the mesh
  Vec3 position{0, 0, 0};
  double indentation = 0;   ///< mm behind the chord (RidgeNotch.h ridgeIndentation)
  int candidates = 0;       ///< ridge vertices within the search radius
};

/// The ridge's deepest indentation within `options.searchRadius` of `near`.
/// `ridge`: a curve on the mesh (e.g. a refined projected ridge), taken at
/// its nearest vertices. Throws std::invalid_argument for a ridge of fewer
/// than two points, options out of range, or no ridge point within the radius.
NotchAnchor notchOnRidge(const TriMesh& mesh, const std::vector<Vec3>& ridge, const Vec3& near,
                         const NotchAnchorOptions& options = {});

/// `curve` moved so that its point `end` (0: first, 1: last) lies on `anchor`:
/// as a whole, or with `fade` by a displacement that falls linearly along the
/// arc to none at the other end (the projection's error is largest at the
/// ligament's lower end, so its upper part keeps its place); every point then
/// put on its closest point of the surface. Throws std::invalid_argument for
/// an empty curve or an end other than 0 / 1.
std::vector<Vec3> anchoredCurve(const TriMesh& mesh, const std::vector<Vec3>& curve, int end, const Vec3& anchor,
                                bool fade = false);

} // namespace hepatica
