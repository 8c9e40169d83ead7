#pragma once
// Closest point on a triangle surface, with the containing triangle and the
// barycentric coordinates: how a landmark is bound to the surface it sits on
// (the binding survives any rigid motion or deformation of the surface that
// keeps its triangles).
#include <array>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "scene/ImageGeometry.h"

class vtkStaticCellLocator;

namespace hepatica {

struct SurfacePoint {
  long long cell = -1;                 // triangle id in the polydata
  std::array<double, 3> bary{0, 0, 0}; // weights of the triangle's three points, sum 1
  Vec3 position{0, 0, 0};              // LPS mm, on the surface
  double distance = 0;                 // from the query point
  bool valid() const { return cell >= 0; }
};

class SurfaceLocator {
public:
  /// Throws std::invalid_argument when `surface` has no triangles or has
  /// polygons that are not triangles (cell ids would not be triangle ids).
  explicit SurfaceLocator(vtkPolyData* surface);
  ~SurfaceLocator();
  SurfaceLocator(const SurfaceLocator&) = delete;
  SurfaceLocator& operator=(const SurfaceLocator&) = delete;

  SurfacePoint closest(const Vec3& lps) const;
  vtkPolyData* surface() const { return surface_; }

private:
  vtkSmartPointer<vtkPolyData> surface_;
  vtkSmartPointer<vtkStaticCellLocator> locator_;
};

/// Barycentric coordinates of `p` (assumed on or near the triangle) in triangle `cell`.
std::array<double, 3> barycentric(vtkPolyData* surface, long long cell, const Vec3& p);

/// The point given by a triangle and barycentric weights; throws
/// std::out_of_range for a cell id that is not a triangle of `surface`.
Vec3 surfacePosition(vtkPolyData* surface, long long cell, const std::array<double, 3>& bary);

} // namespace hepatica
