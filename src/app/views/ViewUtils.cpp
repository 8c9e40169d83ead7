#include "views/ViewUtils.h"

#include <algorithm>
#include <array>
#include <vector>

#include <vtkNew.h>

#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>

#include "scene/DisplayableNode.h"
#include "scene/TransformNode.h"

namespace hepatica {

vtkSmartPointer<vtkMatrix4x4> ijkToWorld(const DisplayableNode* node, const ImageGeometry& g) {
  vtkNew<vtkMatrix4x4> toWorld;
  nodeToWorld(node, toWorld);
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  vtkMatrix4x4::Multiply4x4(toWorld, g.ijkToLPS(), m);
  return m;
}

int axisMostAligned(const vtkMatrix4x4* ijkToWorld, const Vec3& axis) {
  double best = -1;
  int k = 2;
  for (int c = 0; c < 3; ++c) {
    Vec3 col{ijkToWorld->GetElement(0, c), ijkToWorld->GetElement(1, c), ijkToWorld->GetElement(2, c)};
    const double len = std::sqrt(dot(col, col));
    if (len <= 0) continue;
    const double align = std::abs(dot(col, axis)) / len;
    if (align > best + 1e-9) best = align, k = c;
  }
  return k;
}

double spacingAlongAxis(const vtkMatrix4x4* ijkToWorld, const Vec3& axis) {
  const int k = axisMostAligned(ijkToWorld, axis);
  Vec3 col{ijkToWorld->GetElement(0, k), ijkToWorld->GetElement(1, k), ijkToWorld->GetElement(2, k)};
  const double len = std::sqrt(dot(col, col));
  return len > 0 ? len : 1.0;
}

namespace {
// Piecewise-linear colour maps given by a few control colours.
using Stops = std::vector<std::array<double, 3>>;
const Stops& stopsFor(const std::string& name) {
  static const Stops grey{{0, 0, 0}, {1, 1, 1}};
  static const Stops hot{{0, 0, 0}, {0.9, 0, 0}, {1, 0.9, 0}, {1, 1, 1}};
  static const Stops rainbow{{0, 0, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  static const Stops viridis{{0.267, 0.005, 0.329}, {0.229, 0.322, 0.545}, {0.128, 0.567, 0.551},
                             {0.369, 0.789, 0.383}, {0.993, 0.906, 0.144}};
  // Blue (negative) - white (zero) - red (positive): signed distances.
  static const Stops diverging{{0.23, 0.30, 0.75}, {0.55, 0.69, 0.99}, {0.87, 0.87, 0.87}, {0.96, 0.60, 0.48},
                               {0.71, 0.02, 0.15}};
  if (name == "hot") return hot;
  if (name == "rainbow") return rainbow;
  if (name == "viridis") return viridis;
  if (name == "diverging") return diverging;
  return grey;
}
} // namespace

vtkSmartPointer<vtkLookupTable> makeColorMap(const std::string& name, double lo, double hi) {
  const Stops& s = stopsFor(name);
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  lut->SetTableRange(lo, hi);
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0 * (s.size() - 1);
    const size_t k = std::min(static_cast<size_t>(t), s.size() - 2);
    const double f = t - k;
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = s[k][a] * (1 - f) + s[k + 1][a] * f;
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  lut->Build();
  return lut;
}

} // namespace hepatica
