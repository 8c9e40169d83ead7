#include "scene/ModelNode.h"

#include <vtkObjectFactory.h>

namespace hepatica {

vtkStandardNewMacro(ModelNode);

ModelNode::ModelNode() : mesh_(vtkSmartPointer<vtkPolyData>::New()) {}

void ModelNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  DisplayableNode::copyFrom(other);
  if (auto* o = ModelNode::SafeDownCast(const_cast<Node*>(&other))) {
    auto copy = vtkSmartPointer<vtkPolyData>::New();
    copy->DeepCopy(o->mesh_);
    mesh_ = copy;
    Modified();
  }
}

vtkSmartPointer<DisplayNode> ModelNode::createDefaultDisplayNode() const {
  return vtkSmartPointer<ModelDisplayNode>::New();
}

void ModelNode::setPolyData(vtkPolyData* mesh) {
  mesh_ = mesh ? mesh : vtkSmartPointer<vtkPolyData>::New().GetPointer();
  Modified();
}

} // namespace hepatica
