#include "resection/DrawnCurve.h"

#include <cstdio>

namespace hepatica {

DrawnCurve traceDrawnCurve(const SurfaceGraph& graph, const SurfaceLocator& surface, const std::vector<Vec3>& controlPoints,
                           bool closed, double snapToleranceMM) {
  DrawnCurve c;
  for (size_t i = 0; i < controlPoints.size(); ++i) {
    const SurfacePoint s = surface.closest(controlPoints[i]);
    c.anchors.push_back(s.position);
    c.snapDistance.push_back(s.distance);
    if (s.distance > snapToleranceMM) {
      char text[160];
      std::snprintf(text, sizeof text, "control point %zu was %.1f mm off the liver surface (tolerance %.1f mm): snapped onto it",
                    i + 1, s.distance, snapToleranceMM);
      c.warnings.push_back(text);
    }
  }
  c.closed = closed && c.anchors.size() >= 3;
  if (closed && !c.closed && !c.anchors.empty())
    c.warnings.push_back("a closed curve needs at least three control points: left open");
  if (c.anchors.size() == 1) c.path = c.anchors;
  else if (c.anchors.size() >= 2) c.path = surfaceCurveThrough(graph, c.anchors, c.closed, &c.lengthMM);
  return c;
}

} // namespace hepatica
