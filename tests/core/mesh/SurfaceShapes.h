#pragma once
// Generated test surfaces with known answers for the surface-preparation tests.
#include <cmath>

#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkNew.h>
#include <vtkParametricFunctionSource.h>
#include <vtkParametricTorus.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkTriangleFilter.h>

#include "mesh/CgalMeshOps.h"

namespace hepatica::test {

inline vtkSmartPointer<vtkPolyData> cleanTriangles(vtkAlgorithmOutput* port) {
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(port);
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(tri->GetOutputPort());
  clean->ToleranceIsAbsoluteOn(); // parametric seams repeat points up to rounding
  clean->SetAbsoluteTolerance(1e-6);
  clean->Update();
  vtkSmartPointer<vtkPolyData> out = clean->GetOutput();
  return out;
}

/// A closed UV sphere, outward, about (2 + theta * (phi - 2)) vertices.
inline vtkSmartPointer<vtkPolyData> sphere(double radius = 10, int theta = 48, int phi = 24,
                                           const double center[3] = nullptr) {
  vtkNew<vtkSphereSource> s;
  s->SetRadius(radius);
  s->SetThetaResolution(theta);
  s->SetPhiResolution(phi);
  if (center) s->SetCenter(center[0], center[1], center[2]);
  return cleanTriangles(s->GetOutputPort());
}

/// A torus (ring radius R, tube radius r); u x v quads split in two.
inline vtkSmartPointer<vtkPolyData> torus(double ringRadius, double tubeRadius, int u = 48, int v = 24) {
  vtkNew<vtkParametricTorus> torus;
  torus->SetRingRadius(ringRadius);
  torus->SetCrossSectionRadius(tubeRadius);
  vtkNew<vtkParametricFunctionSource> source;
  source->SetParametricFunction(torus);
  source->SetUResolution(u);
  source->SetVResolution(v);
  return cleanTriangles(source->GetOutputPort());
}

/// A genus-1 surface the repair refuses even with cutHandles: its shortest loop
/// round the tube (2 pi 12 = 75 mm) is over the 60 mm limit for cutting a handle.
inline vtkSmartPointer<vtkPolyData> torus() { return torus(30, 12, 48, 24); }

inline double volumeOf(vtkPolyData* mesh) { return signedVolume(soupFromPolyData(mesh)); }

/// Rebuilds a mesh from a soup (to edit triangles freely in tests).
inline vtkSmartPointer<vtkPolyData> fromSoup(const TriangleSoup& s) { return polyDataFromSoup(s); }

inline std::array<double, 3> centroid(const TriangleSoup& s, const std::array<std::int64_t, 3>& t) {
  std::array<double, 3> c{0, 0, 0};
  for (auto i : t)
    for (int k = 0; k < 3; ++k) c[k] += s.points[size_t(i)][k] / 3.0;
  return c;
}

} // namespace hepatica::test
