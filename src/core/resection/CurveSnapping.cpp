#include "resection/CurveSnapping.h"

#include <algorithm>
#include <stdexcept>

#include "mesh/SurfaceLocator.h"

namespace hepatica {

SnappedCurve snapCurveToSurface(const SurfaceCurve& curve, vtkPolyData* surface, double spacing) {
  if (curve.points.empty()) throw std::invalid_argument(curve.name + ": the curve has no points to snap");
  if (!(spacing > 0)) throw std::invalid_argument(curve.name + ": snapping spacing must be positive");
  const SurfaceLocator locator(surface);
  const std::vector<Vec3> samples = resamplePolyline(curve.points, curve.closed, spacing);
  SnappedCurve out;
  out.curve.name = curve.name;
  out.curve.closed = curve.closed;
  double sum = 0;
  for (const Vec3& p : samples) {
    const SurfacePoint q = locator.closest(p);
    out.curve.points.push_back(q.position);
    out.maxDisplacement = std::max(out.maxDisplacement, q.distance);
    sum += q.distance;
  }
  out.meanDisplacement = sum / double(samples.size());
  return out;
}

} // namespace hepatica
