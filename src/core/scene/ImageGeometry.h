#pragma once
// Geometry of a voxel grid in physical space (LPS mm): origin, spacing and a
// direction matrix whose columns are the unit i, j, k axes. The grid's
// vtkImageData itself stays in voxel indices (origin 0, spacing 1), as in
// Slicer, so that oblique volumes are handled by one 4x4 matrix everywhere.
#include <array>

#include <vtkSmartPointer.h>

class vtkMatrix4x4;

namespace hepatica {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>; // row-major, columns = axes

struct ImageGeometry {
  Vec3 origin{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  Mat3 direction{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

  /// IJK -> LPS homogeneous matrix.
  vtkSmartPointer<vtkMatrix4x4> ijkToLPS() const;
  static ImageGeometry fromIJKToLPS(const vtkMatrix4x4* m);

  Vec3 indexToPhysical(const Vec3& ijk) const;
  Vec3 physicalToIndex(const Vec3& lps) const;
  /// Max absolute difference in origin/spacing/direction below tol.
  bool approxEquals(const ImageGeometry& o, double tol = 1e-6) const;
};

} // namespace hepatica
