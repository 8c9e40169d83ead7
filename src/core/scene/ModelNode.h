#pragma once
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "scene/DisplayableNode.h"

namespace hepatica {

/// A surface mesh in LPS mm, with any per-point/per-cell arrays (distance
/// maps, curvature, segment labels).
class ModelNode : public DisplayableNode {
  HEPATICA_NODE(ModelNode, DisplayableNode, "Model")
  void copyFrom(const Node& other) override;
  vtkSmartPointer<DisplayNode> createDefaultDisplayNode() const override;

  vtkPolyData* polyData() const { return mesh_; }
  void setPolyData(vtkPolyData* mesh);
  ModelDisplayNode* modelDisplay() const { return ModelDisplayNode::SafeDownCast(displayNode()); }

protected:
  ModelNode();

private:
  vtkSmartPointer<vtkPolyData> mesh_;
};

} // namespace hepatica
