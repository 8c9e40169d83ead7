#include "landmarks/RidgeNotch.h"
#include "landmarks/SurfacePoint3d.h"

#include <algorithm>

#include <vtkPolyData.h>

namespace hepatica {

namespace {

/// The point at arc length s along the path (linear between its vertices, clamped to the ends).
Eigen::Vector3d atArc(vtkPolyData* surface, const std::vector<int>& path, const std::vector<double>& arc, double s) {
  if (s <= arc.front()) return pointOf(surface, path.front());
  if (s >= arc.back()) return pointOf(surface, path.back());
  const size_t k = size_t(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
  const double t = (s - arc[k - 1]) / std::max(1e-12, arc[k] - arc[k - 1]);
  return (1 - t) * pointOf(surface, path[k - 1]) + t * pointOf(surface, path[k]);
}

} // namespace

std::vector<double> ridgeIndentation(vtkPolyData* surface, const Eigen::MatrixX3d& normals, const std::vector<int>& path,
                                     const std::vector<double>& arc, double window) {
  std::vector<double> out(path.size(), 0.0);
  for (size_t k = 0; k < path.size(); ++k) {
    const Eigen::Vector3d mid =
        0.5 * (atArc(surface, path, arc, arc[k] - window) + atArc(surface, path, arc, arc[k] + window));
    out[k] = (mid - pointOf(surface, path[k])).dot(normals.row(path[k]));
  }
  return out;
}

} // namespace hepatica
