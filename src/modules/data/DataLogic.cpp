#include "DataLogic.h"

#include <algorithm>
#include <stdexcept>

#include "scene/DisplayNode.h"
#include "scene/DisplayableNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

namespace hepatica {

std::vector<Node*> DataLogic::editableNodes() const {
  std::vector<Node*> out;
  if (!scene_) return out;
  for (Node* n : scene_->nodes())
    if (isEditable(n)) out.push_back(n);
  return out;
}

bool DataLogic::isEditable(const Node* node) { return node && !node->hideFromEditors(); }

std::string DataLogic::groupOf(const Node* node) {
  const std::string kind = node ? node->kind() : std::string();
  if (kind == "Volume") return "Volumes";
  if (kind == "Segmentation") return "Segmentations";
  if (kind == "Model") return "Models";
  if (kind == "Markups") return "Markups";
  if (kind == "Transform" || kind.find("Transform") != std::string::npos) return "Transforms";
  return "Other";
}

const std::vector<std::string>& DataLogic::groupOrder() {
  static const std::vector<std::string> order{"Volumes", "Segmentations", "Models",
                                              "Markups", "Transforms",    "Other"};
  return order;
}

bool DataLogic::renameNode(Node* node, const std::string& name) {
  if (!node || name.empty() || node->name() == name) return false;
  UndoStep step(node->scene(), "Rename " + node->name());
  step.save(node);
  node->setName(name);
  return true;
}

void DataLogic::deleteNodes(const std::vector<Node*>& nodes) {
  if (!scene_ || nodes.empty()) return;
  UndoStep step(scene_, nodes.size() == 1 ? "Delete " + nodes.front()->name() : "Delete nodes");
  // Collect IDs first: removing one node may remove another's display node.
  std::vector<std::string> ids;
  for (Node* n : nodes)
    if (n) ids.push_back(n->id());
  for (const auto& id : ids)
    if (Node* n = scene_->nodeByID(id)) scene_->removeNodeAndDisplays(n);
}

static DisplayNode* displayOf(const Node* node) {
  auto* d = DisplayableNode::SafeDownCast(const_cast<Node*>(node));
  return d ? d->displayNode() : nullptr;
}

bool DataLogic::hasVisibility(const Node* node) {
  return DisplayableNode::SafeDownCast(const_cast<Node*>(node)) != nullptr;
}

bool DataLogic::isVisible(const Node* node) {
  DisplayNode* d = displayOf(node);
  return !d || d->visible();
}

bool DataLogic::setVisible(Node* node, bool visible) {
  auto* displayable = DisplayableNode::SafeDownCast(node);
  if (!displayable || !node->scene() || isVisible(node) == visible) return false;
  UndoStep step(node->scene(), visible ? "Show " + node->name() : "Hide " + node->name());
  DisplayNode* d = displayable->displayNode();
  if (!d) {
    step.save(node); // ensureDisplayNode() adds a reference to the data node
    d = displayable->ensureDisplayNode();
  } else {
    step.save(d);
  }
  d->setVisible(visible);
  return true;
}

std::vector<std::string> DataLogic::saveExtensions(const Node* node) {
  const std::string kind = node ? node->kind() : std::string();
  if (kind == "Volume") return {".nrrd", ".nii.gz", ".nii", ".mha", ".mhd", ".nhdr"};
  if (kind == "Segmentation") return {".seg.nrrd", ".nrrd", ".nii.gz"};
  if (kind == "Model") return {".vtp", ".vtk", ".stl", ".ply", ".obj"};
  if (kind == "Markups") return {".mrk.json", ".csv"};
  return {};
}

} // namespace hepatica
