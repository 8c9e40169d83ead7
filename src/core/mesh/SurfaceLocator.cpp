#include "mesh/SurfaceLocator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkStaticCellLocator.h>

namespace hepatica {

namespace {

std::array<Vec3, 3> trianglePoints(vtkPolyData* surface, long long cell) {
  if (cell < 0 || cell >= surface->GetNumberOfCells() || surface->GetCellType(cell) != VTK_TRIANGLE)
    throw std::out_of_range("cell " + std::to_string(cell) + " is not a triangle of the surface (" +
                            std::to_string(surface->GetNumberOfCells()) + " cells)");
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  surface->GetCellPoints(cell, n, ids);
  std::array<Vec3, 3> t;
  for (int k = 0; k < 3; ++k) surface->GetPoint(ids[k], t[k].data());
  return t;
}

} // namespace

SurfaceLocator::SurfaceLocator(vtkPolyData* surface) : surface_(surface) {
  if (!surface || surface->GetNumberOfPolys() == 0) throw std::invalid_argument("surface has no triangles");
  if (surface->GetNumberOfCells() != surface->GetNumberOfPolys())
    throw std::invalid_argument("surface has vertex, line or strip cells besides its triangles");
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  auto it = vtkSmartPointer<vtkCellArrayIterator>::Take(surface->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    it->GetCurrentCell(n, ids);
    if (n != 3) throw std::invalid_argument("surface has polygons with " + std::to_string(n) + " points (triangulate it first)");
  }
  surface->BuildCells();
  locator_ = vtkSmartPointer<vtkStaticCellLocator>::New();
  locator_->SetDataSet(surface);
  locator_->BuildLocator();
}

SurfaceLocator::~SurfaceLocator() = default;

SurfacePoint SurfaceLocator::closest(const Vec3& lps) const {
  SurfacePoint s;
  double query[3] = {lps[0], lps[1], lps[2]}, closest[3], dist2 = 0;
  vtkIdType cell = -1;
  int subId = 0;
  vtkNew<vtkGenericCell> scratch;
  locator_->FindClosestPoint(query, closest, scratch, cell, subId, dist2);
  if (cell < 0) return s;
  s.cell = cell;
  s.position = {closest[0], closest[1], closest[2]};
  s.distance = std::sqrt(dist2);
  s.bary = barycentric(surface_, cell, s.position);
  return s;
}

std::array<double, 3> barycentric(vtkPolyData* surface, long long cell, const Vec3& p) {
  const auto t = trianglePoints(surface, cell);
  double e0[3], e1[3], d[3];
  for (int a = 0; a < 3; ++a) e0[a] = t[1][a] - t[0][a], e1[a] = t[2][a] - t[0][a], d[a] = p[a] - t[0][a];
  auto dot = [](const double* u, const double* v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
  const double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1), d20 = dot(d, e0), d21 = dot(d, e1);
  const double den = d00 * d11 - d01 * d01;
  if (den <= 0) return {1.0, 0.0, 0.0}; // degenerate triangle: its first corner
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return {1.0 - v - w, v, w};
}

Vec3 surfacePosition(vtkPolyData* surface, long long cell, const std::array<double, 3>& bary) {
  const auto t = trianglePoints(surface, cell);
  Vec3 p{0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) p[a] += bary[k] * t[k][a];
  return p;
}

} // namespace hepatica
