#pragma once
// Point location on a spherical triangle mesh: which triangle of a
// bijective map onto the unit sphere contains a given unit vector, with
// barycentric coordinates. Nearest vertex (VTK static point locator, the
// spatial index), then the exact point-in-spherical-triangle test on its
// star, then a visibility walk across edges, and a full scan as the last
// resort, so every query gets an answer.
#include <vector>

#include <vtkSmartPointer.h>

#include "mapping/MeshAdjacency.h"
#include "mapping/TriMesh.h"

class vtkStaticPointLocator;
class vtkPolyData;

namespace hepatica {

struct SphereSample {
  int face = -1;
  Eigen::Vector3d bary = Eigen::Vector3d::Zero(); // of the radial projection onto the flat triangle; sums to 1
  bool exact = true; // false when no triangle contained the point (closest one used)
};

class SphereLocator {
public:
  /// `orientation`: +1 when the sphere's faces are counter-clockwise seen from
  /// outside, -1 when clockwise (the orientation sign of the surface mapped).
  SphereLocator(const Matrix3Xr& sphere, const Faces& faces, double orientation);
  ~SphereLocator();

  SphereSample locate(const Eigen::Vector3d& p) const;
  /// All rows at once (in parallel where OpenMP is available).
  std::vector<SphereSample> locateAll(const Matrix3Xr& points) const;

private:
  bool inside(int face, const Eigen::Vector3d& p, Eigen::Vector3d& bary, int& worstEdge) const;
  SphereSample walk(int start, const Eigen::Vector3d& p) const;
  SphereSample scan(const Eigen::Vector3d& p) const;

  Matrix3Xr sphere_;
  Faces faces_;
  double orientation_;
  CompressedRows star_;                    // vertex -> incident faces
  std::vector<int> neighbor_;              // 3 per face: across the edge opposite corner k (-1 none)
  vtkSmartPointer<vtkPolyData> points_;
  vtkSmartPointer<vtkStaticPointLocator> locator_;
};

} // namespace hepatica
