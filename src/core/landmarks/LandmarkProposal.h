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

#include "landmarks/AnteriorRidge.h"
#include "landmarks/LandmarkTemplate.h"
#include "mesh/SurfaceLocator.h"
#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

class MarkupsNode;

/// The frame the rules read the surface in (docs/landmarks.md "Which frame").
enum class ProposalFrame {
  Patient,       // the file's own axes are L, P, S (surfaces from CT)
  Shape,         // estimated from the shape alone: invariant to a rigid motion of the input
  PrincipalAxes, // principal axes, each matched to the nearest file axis and signed like it
  Auto,          // Patient, unless the shape says the file's axes are not the patient's (chooseProposalFrame)
};

struct ProposalOptions {
  double curvatureRadius = 0;    // mm; <= 0: defaultCurvatureRadius
  ProposalFrame frame = ProposalFrame::Patient;
  RidgeOptions ridge;            // for rules "on": "ridge" and objective "notch"
  double notchWindow = 20;       // mm each side of a ridge vertex for its indentation (RidgeNotch.h)
};

/// "patient", "shape", "principal-axes", "auto" (for the CLI and reports); parse throws std::invalid_argument.
std::string toString(ProposalFrame frame);
ProposalFrame proposalFrameFromString(const std::string& name);

struct SurfaceFrame {
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;          // columns: frame L, P, S directions in LPS
  Eigen::Vector3d lo, hi;        // extent of the surface along each axis (mm from centre)
};

/// Area-weighted moments of a closed surface: centroid, principal axes
/// (columns, by decreasing spread, right-handed; each axis's sign is
/// arbitrary) and the third moments in those axes, of the coordinates divided
/// by their spread: E[y_i y_j y_k] for (ijk) = 000 001 002 011 012 022 111
/// 112 122 222.
struct ShapeMoments {
  Eigen::Vector3d centre, spread;
  Eigen::Matrix3d axes;
  Eigen::Matrix<double, 10, 1> third;
};
ShapeMoments shapeMoments(vtkPolyData* surface);

/// The principal axes with the signs (one of the four right-handed choices)
/// whose third moments agree best with `reference` (third moments in the
/// same layout); `agreement` gets the normalised agreement of the best choice
/// and of the runner-up, when given.
Eigen::Matrix3d signedPrincipalAxes(const ShapeMoments& m, const Eigen::Matrix<double, 10, 1>& reference,
                                    Eigen::Vector2d* agreement = nullptr);

/// The liver's L, P, S axes estimated from its shape alone: the principal
/// axes signed by the mean third moments of livers in a patient frame (the
/// right lobe is thick, the left lobe thin), then turned by the mean rotation
/// between those axes and their patient axes (docs/landmarks.md, learned on
/// the 108 LiTS livers: `landmark_proposal_bench --learn-frame`).
Eigen::Matrix3d shapeAxes(const ShapeMoments& moments);
/// The two learned constants of shapeAxes.
const Eigen::Matrix<double, 10, 1>& liverThirdMoments();
const Eigen::Matrix3d& principalToPatient(); // estimated patient axes = signed principal axes * this

/// What Auto resolves to, and why: the shape frame when the surface's third
/// moments are clearly a liver's (agreement with the learned ones >= 0.4)
/// and its shape frame is more than 60 degrees from the file's axes (on the
/// 122 CT livers in a patient frame, 120 are within 55 degrees; the p2ilf
/// export is 105 off, a 3D-IRCADb mesh read as LPS 176); otherwise the
/// file's axes. Other requests are returned as they are.
struct FrameChoice {
  ProposalFrame frame = ProposalFrame::Patient;
  double agreement = 0;     // of the surface's third moments with a liver's (1: the same)
  double angleToFile = 0;   // degrees between the shape frame and the file's axes
  std::string reason;       // one sentence for reports and notes (Auto only)
};
FrameChoice chooseProposalFrame(vtkPolyData* surface, ProposalFrame requested);

/// Auto for the two livers of a pair (docs/landmarks.md "Session 8"): one
/// frame for both, so that their proposals are read alike. Where Auto would
/// read them differently (one in its file's axes, the other in its shape
/// frame) both are read in the shape frame, the one frame that does not
/// depend on how either file is turned; otherwise what Auto picks for `surface`.
/// Other requests are returned as they are.
FrameChoice choosePairFrame(vtkPolyData* surface, vtkPolyData* other, ProposalFrame requested);

/// The surface's frame for the proposal rules (Auto resolved as above).
SurfaceFrame surfaceFrame(vtkPolyData* surface, ProposalFrame frame);

/// The concavity radius when none is asked for: 5 % of the diagonal of the
/// surface's extent in its frame (wide enough to ignore voxel steps, narrow
/// enough to keep the gallbladder bed and the hilum apart).
double defaultCurvatureRadius(const SurfaceFrame& frame);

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

/// Area-weighted unit vertex normals, flipped as a whole when the surface faces inward.
Eigen::MatrixX3d outwardVertexNormals(vtkPolyData* surface);

/// Concavity of every vertex (see above), for display and tests.
Eigen::VectorXd surfaceConcavity(vtkPolyData* surface, double radius);

struct ProposalDistance {
  std::string label;
  double distance = 0; // mm, proposal to the defined point of the same label
};
/// Distances for the labels that have both a valid proposal and a Defined point in `placed`.
std::vector<ProposalDistance> proposalDistances(const std::vector<LandmarkProposal>& proposals, const MarkupsNode& placed);

} // namespace hepatica
