#pragma once
// A resection curve drawn by hand: control points clicked on (or near) the
// liver surface are snapped onto it, and consecutive points are joined by
// the shortest path along the surface (SurfaceGeodesic), so the whole curve
// lies on the liver.
#include <string>
#include <vector>

#include "mesh/SurfaceLocator.h"
#include "resection/SurfaceGeodesic.h"

namespace hepatica {

struct DrawnCurve {
  std::vector<Vec3> anchors;       ///< the control points, on the surface
  std::vector<double> snapDistance; ///< how far each control point was from the surface (mm)
  std::vector<Vec3> path;          ///< the curve on the surface (the first point not repeated when closed)
  double lengthMM = 0;
  bool closed = false;             ///< closed only with three or more control points
  std::vector<std::string> warnings;
};

struct SnappedPoints {
  std::vector<Vec3> positions;      ///< each point's closest surface point
  std::vector<double> distance;     ///< how far it was from the surface (mm)
  std::vector<std::string> warnings;
};

/// Warns for each point farther than `toleranceMM`, naming it as
/// "<what> <1-based index>", giving the distance and ending in `action`.
SnappedPoints snapPointsToSurface(const SurfaceLocator& surface, const std::vector<Vec3>& points, double toleranceMM,
                                  const std::string& what = "control point", const std::string& action = "snapped onto it");

/// Control points farther than `snapToleranceMM` from the surface are
/// snapped with a warning naming the point (1-based) and the distance.
DrawnCurve traceDrawnCurve(const SurfaceGraph& graph, const SurfaceLocator& surface, const std::vector<Vec3>& controlPoints,
                           bool closed, double snapToleranceMM = 2.0);

} // namespace hepatica
