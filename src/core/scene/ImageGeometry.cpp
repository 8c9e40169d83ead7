#include "scene/ImageGeometry.h"

#include <cmath>

#include <vtkMatrix4x4.h>

namespace hepatica {

vtkSmartPointer<vtkMatrix4x4> ImageGeometry::ijkToLPS() const {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, direction[r][c] * spacing[c]);
    m->SetElement(r, 3, origin[r]);
  }
  return m;
}

ImageGeometry ImageGeometry::fromIJKToLPS(const vtkMatrix4x4* m) {
  ImageGeometry g;
  for (int c = 0; c < 3; ++c) {
    double len = 0;
    for (int r = 0; r < 3; ++r) len += m->GetElement(r, c) * m->GetElement(r, c);
    len = std::sqrt(len);
    g.spacing[c] = len;
    for (int r = 0; r < 3; ++r) g.direction[r][c] = len > 0 ? m->GetElement(r, c) / len : (r == c);
  }
  for (int r = 0; r < 3; ++r) g.origin[r] = m->GetElement(r, 3);
  return g;
}

Vec3 ImageGeometry::indexToPhysical(const Vec3& ijk) const {
  Vec3 p = origin;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p[r] += direction[r][c] * spacing[c] * ijk[c];
  return p;
}

Vec3 ImageGeometry::physicalToIndex(const Vec3& lps) const {
  // Direction is orthonormal for every image we accept, so its inverse is its transpose.
  Vec3 d{lps[0] - origin[0], lps[1] - origin[1], lps[2] - origin[2]};
  Vec3 ijk{0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    double s = 0;
    for (int r = 0; r < 3; ++r) s += direction[r][c] * d[r];
    ijk[c] = s / spacing[c];
  }
  return ijk;
}

bool ImageGeometry::approxEquals(const ImageGeometry& o, double tol) const {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(origin[i] - o.origin[i]) > tol || std::abs(spacing[i] - o.spacing[i]) > tol) return false;
    for (int j = 0; j < 3; ++j)
      if (std::abs(direction[i][j] - o.direction[i][j]) > tol) return false;
  }
  return true;
}

} // namespace hepatica
