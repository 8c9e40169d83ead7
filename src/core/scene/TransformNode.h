#pragma once
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include "scene/ImageGeometry.h"
#include "scene/Node.h"

namespace hepatica {

class DisplayableNode;

/// A linear transform: the matrix maps the child's coordinates to the parent's
/// (LPS mm). Nodes refer to it with the "transform" role.
class TransformNode : public Node {
  HEPATICA_NODE(TransformNode, Node, "Transform")
  void copyFrom(const Node& other) override;
  void writeProperties(nlohmann::json& out) const override;
  void readProperties(const nlohmann::json& in) override;

  const vtkMatrix4x4* matrixToParent() const { return matrix_; }
  void setMatrixToParent(const vtkMatrix4x4* m);
  /// Composition up the chain of parent transforms, to world.
  void matrixToWorld(vtkMatrix4x4* out) const;

protected:
  TransformNode() = default;

private:
  vtkNew<vtkMatrix4x4> matrix_;
};

/// `m` applied to the point `p` (homogeneous w = 1).
Vec3 transformPoint(const vtkMatrix4x4* m, const Vec3& p);
/// Node -> world: the chain of `node`'s parent transforms (identity when it
/// has none or `node` is null).
void nodeToWorld(const DisplayableNode* node, vtkMatrix4x4* out);
/// A world LPS point in `node`'s own coordinates: markups store their points
/// in them, views and picking work in world LPS.
Vec3 worldPointToNode(const DisplayableNode* node, const Vec3& world);
/// A point in `node`'s coordinates in world LPS.
Vec3 nodePointToWorld(const DisplayableNode* node, const Vec3& local);

} // namespace hepatica
