#pragma once
// Small helpers shared by the views (internal header).
#include <cmath>
#include <string>

#include <vtkSmartPointer.h>

#include "scene/ImageGeometry.h"
#include "scene/TransformNode.h"

class vtkLookupTable;
class vtkMatrix4x4;

namespace hepatica {

class DisplayableNode;

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }

// transformPoint, nodeToWorld, worldPointToNode and nodePointToWorld: scene/TransformNode.h.
/// IJK -> world for an image node: nodeToWorld · geometry.ijkToLPS().
vtkSmartPointer<vtkMatrix4x4> ijkToWorld(const DisplayableNode* node, const ImageGeometry& g);

/// Spacing along a direction: the length of the IJK axis most aligned with it.
double spacingAlongAxis(const vtkMatrix4x4* ijkToWorld, const Vec3& axis);
/// Index (0..2) of the IJK axis most aligned with a direction.
int axisMostAligned(const vtkMatrix4x4* ijkToWorld, const Vec3& axis);

/// A 256-entry colour map ("grey", "hot", "rainbow", "viridis", "diverging") over [lo, hi].
vtkSmartPointer<vtkLookupTable> makeColorMap(const std::string& name, double lo, double hi);

} // namespace hepatica
