#pragma once
// Registration of one surface onto another through their spherical maps:
// g = f2^-1 o f1. Each source vertex's image f1(v) is located in the
// target's spherical mesh (SphereLocator) and the target's 3D positions are
// interpolated there. The same correspondence transfers per-vertex and
// per-face data and points/curves between the surfaces.
#include <vector>

#include <vtkSmartPointer.h>

#include "mapping/SphereLocator.h"
#include "mapping/TriMesh.h"
#include "util/Progress.h"

class vtkDataArray;
class vtkPolyData;

namespace hepatica {

/// The target side of a correspondence: its mesh, its sphere and the locator.
class SphericalCorrespondence {
public:
  SphericalCorrespondence(const TriMesh& target, const Matrix3Xr& targetSphere);
  const TriMesh& target() const { return target_; }
  const Matrix3Xr& targetSphere() const { return sphere_; }
  std::vector<SphereSample> locate(const Matrix3Xr& spherePoints) const { return locator_.locateAll(spherePoints); }
  Eigen::Vector3d position(const SphereSample& s) const;

private:
  TriMesh target_;
  Matrix3Xr sphere_;
  SphereLocator locator_;
};

struct RegistrationResult {
  Matrix3Xr registered;                 // g(v) per source vertex: source connectivity, target geometry
  std::vector<SphereSample> vertexSamples; // where each source vertex lands in the target's sphere
  std::vector<SphereSample> faceSamples;   // where each source face centroid lands
  Matrix3Xr displacement;               // registered - source
  Eigen::VectorXd distanceToTarget;     // signed distance of each registered vertex to the target surface
  int inexact = 0;                      // samples that fell in no triangle (closest used)
  double seconds = 0.0;
};

/// `sourceSphere`: f1 (landmark-aligned to the target's sphere); `targetSphere`: f2.
RegistrationResult registerThroughSphere(const TriMesh& source, const Matrix3Xr& sourceSphere,
                                         const SphericalCorrespondence& target, Progress& progress = noProgress());

/// The registered source as polydata with point arrays "Displacement"
/// (vector), "DisplacementMagnitude" and "DistanceToTarget".
vtkSmartPointer<vtkPolyData> registeredPolyData(const TriMesh& source, const RegistrationResult& r);

/// A target point array onto the source vertices: barycentric interpolation
/// for floating-point arrays, the value of the nearest corner for integer
/// arrays (labels must not be averaged).
vtkSmartPointer<vtkDataArray> transferPointData(vtkDataArray* targetPointArray, const SphericalCorrespondence& target,
                                                const RegistrationResult& r);
/// A target cell array onto the source faces (value of the face the source face centroid lands in).
vtkSmartPointer<vtkDataArray> transferCellData(vtkDataArray* targetCellArray, const RegistrationResult& r);

/// Points on (or near) the source surface to the target surface: closest
/// point on the source, its spherical image, the target position there.
/// Curves are point sequences and go through the same function.
Matrix3Xr transferPoints(const Matrix3Xr& sourcePoints, const TriMesh& source, const Matrix3Xr& sourceSphere,
                         const SphericalCorrespondence& target);

} // namespace hepatica
