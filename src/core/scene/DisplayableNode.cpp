#include "scene/DisplayableNode.h"

#include "scene/Scene.h"
#include "scene/TransformNode.h"

namespace hepatica {

DisplayNode* DisplayableNode::ensureDisplayNode() {
  if (DisplayNode* d = displayNode()) return d;
  if (!scene()) return nullptr;
  vtkSmartPointer<DisplayNode> d = createDefaultDisplayNode();
  d->setName(name() + " display");
  scene()->addNode(d);
  setReference(role::Display, d->id());
  return d;
}

TransformNode* DisplayableNode::parentTransform() const {
  return referenced<TransformNode>(role::Transform);
}

} // namespace hepatica
