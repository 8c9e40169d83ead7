#pragma once
// Template landmarks that lie on the resection paths (the paper's Figure 6:
// 3-5 and 7-9 are "intersections of resection paths" along the left, middle
// and right hepatic veins, 10 and 11 where the virtual paths along the
// portal veins leave the surface where it curves most), placed from a
// hepatectomy plan's paths rather than by the surface-only proposal rules,
// which can only guess where the veins run. A landmark's "fromPath" rule
// (LandmarkTemplate.h) names the path and the point on it:
//   superior / inferior - the open path's end farther along S / -S (the end
//                         of a boundary between two segment groups is where
//                         it meets another path); on a closed path, its
//                         point farthest that way. The three hepatic-vein
//                         paths end at the same two junctions (the
//                         confluence, the hilum), so on them this rule
//                         gives nearly one point for three landmarks;
//   concave             - the path point where the surface is most concave
//                         (surfaceConcavity, LandmarkProposal.h);
//   outline, side superior / inferior
//                       - where the path crosses the liver's outline in the
//                         anterior view (the outward normal turns from facing
//                         anterior to facing posterior), the crossing
//                         farthest along side: for a hepatic-vein path, the
//                         top of the dome and the inferior border, apart for
//                         each vein; without a crossing on that side of the
//                         path's centroid, the path's point farthest along
//                         side;
//   crossing, with PATH, side anterior / posterior / superior / inferior /
//   left / right        - where the path meets the other path (the Couinaud
//                         portal plane cuts each hepatic-vein plane on the
//                         anterior and on the posterior surface), the meeting
//                         farthest along side; with the other path missing,
//                         not met, or met only on the other side, the path's
//                         point farthest along side (noted).
// Sides are read in the proposal frame (ProposalFrame), as the surface rules.
#include <vector>

#include "landmarks/LandmarkProposal.h"
#include "landmarks/LandmarkTemplate.h"
#include "resection/ResectionPaths.h"

class vtkPolyData;

namespace hepatica {

struct PathLandmarkOptions {
  double curvatureRadius = 0; // mm, for "concave"; <= 0: defaultCurvatureRadius of the frame
  ProposalFrame frame = ProposalFrame::Patient; // the axes the sides are read along (Auto resolved)
  /// Two paths meet where their polylines come this close (mm); <= 0: twice
  /// the larger mean point spacing of the two (a path that ends on another
  /// stops within a triangle of it).
  double crossingTolerance = 0;
};

/// Places every landmark of `t` whose fromPath rule names one of `paths`
/// (by name; the longest piece where several share it) on `surface`,
/// snapped to it, replacing that landmark's entry in `proposals` (one entry
/// per template landmark, in order, as proposeLandmarks returns them; an
/// empty vector is filled with unplaced entries first). A landmark whose
/// path is not given keeps its entry, with a note saying so. Returns how
/// many were placed from paths. Throws std::invalid_argument for a surface
/// without triangles or a `proposals` of another length.
int placeOnResectionPaths(std::vector<LandmarkProposal>& proposals, vtkPolyData* surface, const LandmarkTemplate& t,
                          const std::vector<SurfaceCurve>& paths, const PathLandmarkOptions& options = {});

/// Where polyline `a` comes within `tolerance` mm of polyline `b`: one
/// point of `a` per run of consecutive points within reach (the closest of
/// the run), in the order of `a`.
std::vector<Vec3> pathMeetings(const SurfaceCurve& a, const SurfaceCurve& b, double tolerance);

} // namespace hepatica
