#include "resection/BendableResectionSurface.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <vtkBox.h>
#include <vtkCellArray.h>
#include <vtkClipPolyData.h>
#include <vtkPoints.h>
#include <vtkPolyDataNormals.h>

#include "scene/VectorMath.h"

namespace hepatica {

namespace {

struct Range2 {
  double a0 = std::numeric_limits<double>::max(), a1 = -std::numeric_limits<double>::max();
  double b0 = a0, b1 = a1;
  void add(double a, double b) { a0 = std::min(a0, a), a1 = std::max(a1, a), b0 = std::min(b0, b), b1 = std::max(b1, b); }
};

} // namespace

std::vector<Vec3> handleGridOnPlane(const Plane& plane, const TriMesh& liver, int n) {
  if (n < 2) throw std::invalid_argument("resection surface: a handle grid needs at least 2 x 2 handles");
  if (liver.vertexCount() == 0) throw std::invalid_argument("resection surface: the liver surface has no vertices");
  const ResectionSurface frame = ResectionSurface::fromPlane(plane);
  Range2 r;
  for (int i = 0; i < liver.vertexCount(); ++i) {
    const Vec3 d = sub(vertexPosition(liver, i), plane.point);
    r.add(dot(d, frame.u()), dot(d, frame.v()));
  }
  const double insetA = 0.1 * (r.a1 - r.a0), insetB = 0.1 * (r.b1 - r.b0);
  std::vector<Vec3> handles;
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col)
      handles.push_back(frame.pointAt(r.a0 + insetA + (r.a1 - r.a0 - 2 * insetA) * col / (n - 1),
                                      r.b0 + insetB + (r.b1 - r.b0 - 2 * insetB) * row / (n - 1)));
  return handles;
}

vtkSmartPointer<vtkPolyData> resectionSurfaceMesh(const ResectionSurface& surface, const Bounds& box, int resolution,
                                                  double marginMM) {
  resolution = std::max(resolution, 2);
  const Bounds grown{box[0] - marginMM, box[1] + marginMM, box[2] - marginMM,
                     box[3] + marginMM, box[4] - marginMM, box[5] + marginMM};
  // The box's shadow on the plane (its 8 corners): the spline covers it all,
  // whatever the tilt, and the clip trims what lies outside the box.
  Range2 r;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner{grown[c & 1], grown[2 + ((c >> 1) & 1)], grown[4 + ((c >> 2) & 1)]};
    const Vec3 d = sub(corner, surface.plane().point);
    r.add(dot(d, surface.u()), dot(d, surface.v()));
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int j = 0; j <= resolution; ++j)
    for (int i = 0; i <= resolution; ++i) {
      const Vec3 p = surface.pointAt(r.a0 + (r.a1 - r.a0) * i / resolution, r.b0 + (r.b1 - r.b0) * j / resolution);
      points->InsertNextPoint(p.data());
    }
  vtkNew<vtkCellArray> triangles;
  const auto id = [&](int i, int j) { return vtkIdType(j * (resolution + 1) + i); };
  for (int j = 0; j < resolution; ++j)
    for (int i = 0; i < resolution; ++i) {
      const vtkIdType a[3] = {id(i, j), id(i + 1, j), id(i + 1, j + 1)}, b[3] = {id(i, j), id(i + 1, j + 1), id(i, j + 1)};
      triangles->InsertNextCell(3, a);
      triangles->InsertNextCell(3, b);
    }
  vtkNew<vtkPolyData> sheet;
  sheet->SetPoints(points);
  sheet->SetPolys(triangles);
  vtkNew<vtkBox> clipBox;
  clipBox->SetBounds(grown.data());
  vtkNew<vtkClipPolyData> clip;
  clip->SetInputData(sheet);
  clip->SetClipFunction(clipBox);
  clip->InsideOutOn(); // keep what is inside the box
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputConnection(clip->GetOutputPort());
  normals->SplittingOff();
  normals->ConsistencyOff(); // the grid is already consistently ordered
  normals->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(normals->GetOutput());
  return out;
}

} // namespace hepatica
