#pragma once
// Template landmarks that lie on the resection paths (the paper's Figure 6:
// 3-5 and 7-9 are where the paths along the left, middle and right hepatic
// veins meet the other paths, 10 and 11 where the virtual paths along the
// portal veins leave the surface where it curves most), placed from a
// hepatectomy plan's paths rather than by the surface-only proposal rules,
// which can only guess where the veins run. A landmark's "fromPath" rule
// (LandmarkTemplate.h) names the path and the point on it:
//   superior / inferior - the open path's end farther along S / -S (the end
//                         of a boundary between two segment groups is where
//                         it meets another path); on a closed path, its
//                         point farthest that way;
//   concave             - the path point where the surface is most concave
//                         (surfaceConcavity, LandmarkProposal.h).
#include <vector>

#include "landmarks/LandmarkProposal.h"
#include "landmarks/LandmarkTemplate.h"
#include "resection/ResectionPaths.h"

class vtkPolyData;

namespace hepatica {

struct PathLandmarkOptions {
  double curvatureRadius = 0; // mm, for "concave"; <= 0: 5 % of the bounding-box diagonal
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

} // namespace hepatica
