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
#include <string>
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

/// `curve` with both ends on anchors (`first` for its first point, `last` for
/// its last): each point moved by the two ends' displacements blended by its
/// arc-length fraction (the first end's falls linearly to none at the last
/// end, and the other way round), then put on its closest surface point. The
/// projection gives the curve's course between ends found on the liver itself
/// (e.g. the ligament between its superior end and the umbilical notch).
/// Throws std::invalid_argument for a curve of fewer than two points.
std::vector<Vec3> bothEndsAnchoredCurve(const TriMesh& mesh, const std::vector<Vec3>& curve, const Vec3& first,
                                        const Vec3& last);

/// The ligament's end points proposed on a liver's own surface (LPS): the
/// umbilical notch (shape-model-11 landmark 3: the deepest indentation of the
/// traced anterior ridge, docs/landmarks.md "Session 8") and the ligament's
/// superior end (hepatectomy-11 landmark 1). No annotation is used.
struct LigamentEnds {
  Vec3 notch{0, 0, 0}, superior{0, 0, 0};
};
/// Throws std::invalid_argument (naming `liverName`) when a rule places nothing.
LigamentEnds proposedLigamentEnds(const TriMesh& mesh, const std::string& liverName = "liver");

/// A curve projected from a target liver onto a source liver, anchored on the
/// source's proposed ligament ends: the end of `targetCurve` nearer the
/// target's notch marks which projected end goes to the source's notch (faded,
/// anchoredCurve), and with `superior` the other end goes to the source's
/// superior end too (bothEndsAnchoredCurve). `anchoredEnd` is for
/// CurveRefinementOptions::anchoredEnd (0 / 1: the notch end; 2: both).
struct AnchoredProjection {
  std::vector<Vec3> curve;
  int anchoredEnd = -1;
};
/// Throws std::invalid_argument for curves of fewer than two points.
AnchoredProjection anchorOnLigamentEnds(const TriMesh& source, const LigamentEnds& sourceEnds,
                                        const LigamentEnds& targetEnds, const std::vector<Vec3>& targetCurve,
                                        const std::vector<Vec3>& projected, bool superior);

} // namespace hepatica
