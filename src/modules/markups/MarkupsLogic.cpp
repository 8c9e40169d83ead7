#include "MarkupsLogic.h"

#include <algorithm>

#include "io/MarkupsIO.h"
#include "scene/DisplayNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"

namespace hepatica {

std::string MarkupsLogic::defaultName(MarkupsNode::Type type) {
  switch (type) {
  case MarkupsNode::Type::PointList: return "Points";
  case MarkupsNode::Type::OpenCurve: return "Curve";
  case MarkupsNode::Type::ClosedCurve: return "ClosedCurve";
  case MarkupsNode::Type::Plane: return "Plane";
  }
  return "Markups";
}

MarkupsNode* MarkupsLogic::createMarkups(MarkupsNode::Type type, const std::string& name) {
  if (!scene_) return nullptr;
  UndoStep step(scene_, "New " + defaultName(type));
  auto node = vtkSmartPointer<MarkupsNode>::New();
  node->setType(type);
  node->setName(name.empty() ? scene_->uniqueName(defaultName(type)) : name);
  scene_->addNode(node);
  node->ensureDisplayNode();
  activeID_ = node->id();
  return node;
}

MarkupsNode* MarkupsLogic::activeMarkups() const {
  return scene_ ? MarkupsNode::SafeDownCast(scene_->nodeByID(activeID_)) : nullptr;
}

void MarkupsLogic::setActiveMarkups(MarkupsNode* node) { activeID_ = node ? node->id() : std::string(); }

bool MarkupsLogic::validIndex(const MarkupsNode* node, int index) {
  return node && index >= 0 && index < node->pointCount();
}

int MarkupsLogic::addPoint(MarkupsNode* node, const Vec3& lps, const std::string& label) {
  ControlPoint p;
  p.position = lps;
  p.label = label;
  return addControlPoint(node, p);
}

int MarkupsLogic::addControlPoint(MarkupsNode* node, const ControlPoint& point) {
  if (!node || node->locked()) return -1;
  if (node->maximumPoints() > 0 && node->pointCount() >= node->maximumPoints()) return -1;
  UndoStep step(node->scene(), "Add point");
  step.save(node);
  return node->addControlPoint(point);
}

bool MarkupsLogic::movePoint(MarkupsNode* node, int index, const Vec3& lps) {
  if (!validIndex(node, index) || node->locked() || node->point(index).locked) return false;
  const ControlPoint& p = node->point(index);
  if (p.position == lps && p.status == PositionStatus::Defined) return false;
  UndoStep step(node->scene(), "Move point");
  step.save(node);
  node->setPointPosition(index, lps);
  return true;
}

int MarkupsLogic::removePoints(MarkupsNode* node, std::vector<int> indices) {
  if (!node || node->locked()) return 0;
  // Highest index first so the remaining indices stay valid.
  std::sort(indices.begin(), indices.end(), std::greater<int>());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  indices.erase(std::remove_if(indices.begin(), indices.end(),
                               [&](int i) { return !validIndex(node, i) || node->point(i).locked; }),
                indices.end());
  if (indices.empty()) return 0;
  UndoStep step(node->scene(), indices.size() == 1 ? "Delete point" : "Delete points");
  step.save(node);
  ModifyScope batch(node); // one ModifiedEvent for the whole removal
  for (int i : indices) node->removePoint(i);
  return static_cast<int>(indices.size());
}

bool MarkupsLogic::renamePoint(MarkupsNode* node, int index, const std::string& label) {
  if (!validIndex(node, index) || node->point(index).label == label) return false;
  UndoStep step(node->scene(), "Rename point");
  step.save(node);
  node->setPointLabel(index, label);
  return true;
}

bool MarkupsLogic::renameMarkups(MarkupsNode* node, const std::string& name) {
  if (!node || name.empty() || node->name() == name) return false;
  UndoStep step(node->scene(), "Rename " + node->name());
  step.save(node);
  node->setName(name);
  return true;
}

bool MarkupsLogic::setLocked(MarkupsNode* node, bool locked) {
  if (!node || node->locked() == locked) return false;
  UndoStep step(node->scene(), locked ? "Lock markups" : "Unlock markups");
  step.save(node);
  node->setLocked(locked);
  return true;
}

bool MarkupsLogic::setPointLocked(MarkupsNode* node, int index, bool locked) {
  if (!validIndex(node, index) || node->point(index).locked == locked) return false;
  UndoStep step(node->scene(), locked ? "Lock point" : "Unlock point");
  step.save(node);
  node->setPointLocked(index, locked);
  return true;
}

void MarkupsLogic::save(const std::vector<MarkupsNode*>& nodes, const std::string& path) {
  io::writeMarkups(nodes, path);
}

} // namespace hepatica
