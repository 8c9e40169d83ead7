#pragma once
#include "scene/DisplayNode.h"
#include "scene/Node.h"

namespace hepatica {

class TransformNode;

/// A data node that can be shown: it references its display node(s) and an
/// optional parent transform.
class DisplayableNode : public Node {
public:
  vtkAbstractTypeMacro(DisplayableNode, Node);

  /// The first display node, or nullptr.
  DisplayNode* displayNode() const { return referenced<DisplayNode>(role::Display); }
  /// The display node, creating the default kind in the scene when missing.
  /// Requires the node to be in a scene.
  DisplayNode* ensureDisplayNode();
  /// The concrete display node class this data is shown with.
  virtual vtkSmartPointer<DisplayNode> createDefaultDisplayNode() const = 0;

  TransformNode* parentTransform() const;

protected:
  DisplayableNode() = default;
};

} // namespace hepatica
