#pragma once
// Projection of resection curves from one liver onto another through their
// landmark-aligned spherical maps (mapping/: conformal map of each surface,
// FLASH alignment of the source's sphere to the target's landmarks), and the
// Hausdorff statistics the paper reports for projected against correct
// paths (Tables 4 and 5: maximum, minimum, mean and RMS distance).
#include <vector>

#include "mapping/TriMesh.h"
#include "scene/ImageGeometry.h"
#include "util/Progress.h"

namespace hepatica {

/// Symmetric point-to-curve distances: every point of each curve to the
/// other polyline (segments, not only its points), pooled (mm).
struct CurveDistance {
  double max = 0, min = 0, mean = 0, rms = 0;
};
CurveDistance curveDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b);
/// The mean of each statistic over curves (the tables' "Average" row).
CurveDistance averageDistance(const std::vector<CurveDistance>& perCurve);

struct LiverCorrespondence {
  TriMesh source, target;
  Matrix3Xr sourceSphere; ///< FLASH map of the source, aligned to the target's landmarks
  Matrix3Xr targetSphere; ///< conformal map of the target
  double landmarkMismatchAfter = 0; ///< mean landmark distance on the sphere after alignment
};

/// Maps both closed genus-0 livers and aligns the source's sphere to the
/// target's at the landmark vertices (same order in both lists).
LiverCorrespondence correspondLivers(const TriMesh& source, const std::vector<int>& sourceLandmarks,
                                     const TriMesh& target, const std::vector<int>& targetLandmarks,
                                     double gamma = 10.0, Progress& progress = noProgress());

/// A curve on (or near) the target surface onto the source surface.
std::vector<Vec3> projectTargetCurve(const LiverCorrespondence& c, const std::vector<Vec3>& targetCurve);

} // namespace hepatica
