#pragma once
// Two demo livers for the module tests: the phantom's liver surface and a
// smoothly deformed copy (scaled, rotated, bent), with the deformation
// known so landmarks can be carried over exactly.
#include <cmath>

#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "core/landmarks/PhantomLiver.h"
#include "mesh/SurfacePreparation.h"

namespace hepatica::test {

inline Vec3 deformLiver(const Vec3& p) {
  const double a = 10.0 * M_PI / 180.0;
  const double x = 1.08 * p[0], y = 0.95 * p[1], z = 1.02 * p[2];
  const double bend = 0.0012 * (x + 40) * (x + 40);
  return {std::cos(a) * x - std::sin(a) * y + 25, std::sin(a) * x + std::cos(a) * y - 10, z + bend};
}

inline vtkSmartPointer<vtkPolyData> deformedCopy(vtkPolyData* liver) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(liver);
  vtkPoints* pts = out->GetPoints();
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) {
    Vec3 p;
    pts->GetPoint(i, p.data());
    const Vec3 q = deformLiver(p);
    pts->SetPoint(i, q.data());
  }
  out->GetPointData()->RemoveArray("Normals");
  return out;
}

/// The phantom's decimated label surface as it comes (built once per test
/// binary: the phantom takes a few seconds).
inline const PhantomLiver& rawDemoLiver() {
  static const PhantomLiver liver = makePhantomLiver();
  return liver;
}

/// Like a user, the tests prepare the label surface (repair and isotropic
/// remeshing to 12k vertices) before mapping.
inline const PhantomLiver& demoLiver() {
  static const PhantomLiver liver = [] {
    PhantomLiver l = rawDemoLiver();
    l.surface = prepareSurface(l.surface).mesh;
    return l;
  }();
  return liver;
}

} // namespace hepatica::test
