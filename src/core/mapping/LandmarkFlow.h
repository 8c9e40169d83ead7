#pragma once
// Landmarks carried to their targets on the sphere by the flow of a smooth
// tangent vector field (FLASH's last resort, docs/mapping.md "Session 5:
// FLASH robustness"). Each step moves every vertex by exp_x(v(x)), with
// v a sum of Gaussian bumps centred on the landmarks that interpolates the
// landmarks' steps along their geodesics. A step whose field is Lipschitz
// below 1 is a diffeomorphism of the sphere, so the steps compose to one;
// a step is kept only when it turns no triangle over (the mesh samples the
// flow), halved otherwise. Unlike harmonic or Beltrami solves with the
// landmarks as constraints, nothing here has an energy that large
// displacements drive to fold: the landmarks may move far and past each
// other, the map only gets more distorted between them.
#include <vector>

#include "mapping/TriMesh.h"
#include "util/Progress.h"

namespace hepatica {

struct LandmarkFlowOptions {
  double width = 0.7;      // of the Gaussian bumps, radians (docs/mapping.md: 0.7 unfolds more tsmcn pairs than 0.3 or landmark-spacing widths)
  /// Bound on the field's Lipschitz estimate per step (the fold check
  /// decides). With the sampled strain FLASH uses 0.2: at 0.5 the large-twist
  /// test's flow takes 8 steps and the relaxation after it finds no
  /// fold-free gain, at 0.2 19 steps and it does.
  double maxStrain = 0.5;
  /// The Lipschitz estimate: the field's largest strain along the mesh's
  /// edges (on), or the analytic bound sum_j |c_j| / sigma_j e^(-1/2) (off),
  /// which sums coefficients that cancel: where two landmarks pull apart it
  /// is 300-500x the sampled strain and the flow crawls thousands of steps
  /// (docs/mapping.md "Session 10"). Its large steps stall (and release
  /// landmarks) sooner where landmarks block each other, so off by default.
  bool sampledLipschitz = false;
  int maxSteps = 1500;     // steps tried (kept or not); the successes measured took at most 603
  double minStep = 1e-7;   // fraction of the remaining way; below it the flow gives up
  /// Where the flow would give up (step below minStep, or maxSteps steps
  /// since the last release), the landmark it is blocked at is released (no
  /// longer pulled; it moves with its surroundings) and the others go on;
  /// off, the flow stops there. The flow is the same up to the first stall.
  bool releaseBlocked = false;
};

struct LandmarkFlowResult {
  Matrix3Xr sphere;
  bool reached = false;     // every landmark on its target (to round-off) and no triangle turned over
  int steps = 0, rejected = 0;
  double remaining = 0.0;   // largest angle (rad) still between a landmark and its target
  std::vector<int> released; // positions in `landmarks` (releaseBlocked), in the order released
  std::vector<double> remainingPerLandmark; // angle (rad) between each landmark and its target at the end
};

/// `sphere`: a bijective map onto the unit sphere (no face turned over for
/// `orientation`, the sign of the surface's volume); `targets`: one row per
/// landmark vertex, unit vectors.
LandmarkFlowResult flowLandmarks(const Faces& F, double orientation, Matrix3Xr sphere, const std::vector<int>& landmarks,
                                 const Matrix3Xr& targets, const LandmarkFlowOptions& options = {},
                                 Progress& progress = noProgress());

} // namespace hepatica
