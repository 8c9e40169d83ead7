#pragma once
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include "scene/Node.h"

namespace hepatica {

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

} // namespace hepatica
