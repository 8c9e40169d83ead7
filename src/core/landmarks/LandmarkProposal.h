#pragma once
// Automatic landmark proposal from the surface alone (docs/landmarks.md).
//
// The surface is read in a patient frame: by default the LPS axes (surfaces
// from CT are in patient coordinates, and a liver's principal axes are no
// anatomical frame: on the phantom they are tilted ~45 degrees from L and S,
// docs/landmarks.md); optionally its principal axes, each matched to the
// nearest LPS axis and signed like it, for surfaces in a slightly rotated
// frame. `u` is the position in that frame scaled to [0, 1] over the
// bounding box (u_L = 0 at the patient's right end, u_P = 0 anterior,
// u_S = 0 inferior). A template landmark's rule picks one
// vertex among those inside its region (ranges of u) whose normal agrees
// with the rule's normal (dot >= minNormal):
//   extreme  - farthest along `direction` (L, P, S components, mm);
//   nearest  - closest to `anchor` (u coordinates);
//   concave / convex - highest / lowest concavity, the mean height of the
//              neighbourhood (radius curvatureRadius) above the tangent
//              plane, in units of that radius (a curvature-ridge measure
//              that ignores voxel-scale noise).
// An optional bias {direction, weight} adds weight * (u . direction) to the
// score of any objective (e.g. "the lowest of the concave points").
// An optional near {label or rule, radius} keeps the candidates within radius
// mm of an earlier landmark's proposal, or of the vertex an inline rule picks
// (the gallbladder bed lies just above the fundus).
// Empty candidate sets relax the normal test, then the region (noted).
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "landmarks/LandmarkTemplate.h"
#include "mesh/SurfaceLocator.h"
#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

class MarkupsNode;

struct ProposalOptions {
  double curvatureRadius = 0;    // mm; <= 0: 5 % of the bounding-box diagonal
  bool principalAxes = false;    // true: principal axes matched to L, P, S
};

struct SurfaceFrame {
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;          // columns: frame L, P, S directions in LPS
  Eigen::Vector3d lo, hi;        // extent of the surface along each axis (mm from centre)
};

/// Principal axes of the surface's points matched to L, P, S (or the LPS axes).
SurfaceFrame surfaceFrame(vtkPolyData* surface, bool principalAxes = true);

struct LandmarkProposal {
  std::string label, name;
  SurfacePoint point;            // cell + barycentric on the surface
  int vertex = -1;
  std::string note;              // how the rule had to be relaxed, or why there is no proposal
  bool valid() const { return vertex >= 0; }
};

/// One entry per template landmark (invalid where the landmark has no rule).
/// Throws std::invalid_argument for a surface without triangles.
std::vector<LandmarkProposal> proposeLandmarks(vtkPolyData* surface, const LandmarkTemplate& t,
                                               const ProposalOptions& options = {}, Progress& progress = noProgress());

/// Concavity of every vertex (see above), for display and tests.
Eigen::VectorXd surfaceConcavity(vtkPolyData* surface, double radius);

struct ProposalDistance {
  std::string label;
  double distance = 0; // mm, proposal to the defined point of the same label
};
/// Distances for the labels that have both a valid proposal and a Defined point in `placed`.
std::vector<ProposalDistance> proposalDistances(const std::vector<LandmarkProposal>& proposals, const MarkupsNode& placed);

} // namespace hepatica
