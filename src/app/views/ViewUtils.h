#pragma once
// Small helpers shared by the views (internal header).
#include <cmath>
#include <string>

#include <vtkSmartPointer.h>

#include "scene/ImageGeometry.h"
#include "scene/TransformNode.h"
#include "scene/VectorMath.h"

class vtkLookupTable;
class vtkMatrix4x4;

namespace hepatica {

class DisplayableNode;

// dot, cross, add, sub, scale: scene/VectorMath.h.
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
