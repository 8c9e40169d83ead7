#include "resection/DrawnCurve.h"

#include <cstdio>

namespace hepatica {

SnappedPoints snapPointsToSurface(const SurfaceLocator& surface, const std::vector<Vec3>& points, double toleranceMM,
                                  const std::string& what, const std::string& action) {
  SnappedPoints out;
  for (size_t i = 0; i < points.size(); ++i) {
    const SurfacePoint s = surface.closest(points[i]);
    out.positions.push_back(s.position);
    out.distance.push_back(s.distance);
    if (s.distance > toleranceMM) {
      char text[160];
      std::snprintf(text, sizeof text, " %zu was %.1f mm off the liver surface (tolerance %.1f mm): ", i + 1, s.distance,
                    toleranceMM);
      out.warnings.push_back(what + text + action);
    }
  }
  return out;
}

DrawnCurve traceDrawnCurve(const SurfaceGraph& graph, const SurfaceLocator& surface, const std::vector<Vec3>& controlPoints,
                           bool closed, double snapToleranceMM) {
  DrawnCurve c;
  SnappedPoints snapped = snapPointsToSurface(surface, controlPoints, snapToleranceMM);
  c.anchors = std::move(snapped.positions);
  c.snapDistance = std::move(snapped.distance);
  c.warnings = std::move(snapped.warnings);
  c.closed = closed && c.anchors.size() >= 3;
  if (closed && !c.closed && !c.anchors.empty())
    c.warnings.push_back("a closed curve needs at least three control points: left open");
  if (c.anchors.size() == 1) c.path = c.anchors;
  else if (c.anchors.size() >= 2) c.path = surfaceCurveThrough(graph, c.anchors, c.closed, &c.lengthMM);
  return c;
}

} // namespace hepatica
