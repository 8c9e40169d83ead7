#include "scene/UndoStack.h"

#include <algorithm>

#include "scene/Node.h"
#include "scene/Scene.h"

namespace hepatica {

void UndoStack::beginStep(const std::string& label) {
  if (restoring_) return;
  if (depth_++ == 0) open_ = Step{label, {}};
}

void UndoStack::endStep() {
  if (restoring_ || depth_ == 0) return;
  if (--depth_ > 0) return;
  if (open_.entries.empty()) return;
  undo_.push_back(std::move(open_));
  open_ = Step{};
  while (undo_.size() > maxSteps_) undo_.pop_front();
  redo_.clear();
  notify();
}

void UndoStack::saveState(Node* node, const std::string& label) {
  if (!node || restoring_) return;
  bool own = depth_ == 0;
  if (own) beginStep(label);
  record(node, scene_->contains(node));
  if (own) endStep();
}

void UndoStack::saveState(Node* node, vtkSmartPointer<Node> snapshot, const std::string& label) {
  if (!node || restoring_) return;
  bool own = depth_ == 0;
  if (own) beginStep(label);
  record(node, scene_->contains(node), snapshot);
  if (own) endStep();
}

void UndoStack::recordAdd(Node* node) {
  if (depth_ > 0 && !restoring_) record(node, false);
}

void UndoStack::recordRemove(Node* node) {
  if (depth_ > 0 && !restoring_) record(node, true);
}

void UndoStack::record(Node* node, bool existed, vtkSmartPointer<Node> snapshot) {
  // The first snapshot in a step is the state before the step: keep it.
  const std::string& id = node->id();
  bool known = std::any_of(open_.entries.begin(), open_.entries.end(),
                           [&](const Entry& e) { return !id.empty() && e.id == id; });
  if (known) return;
  open_.entries.push_back({id, existed ? (snapshot ? snapshot : node->clone()) : nullptr});
}

UndoStack::Step UndoStack::apply(const Step& step) {
  Step inverse{step.label, {}};
  restoring_ = true;
  scene_->startBatch();
  for (auto it = step.entries.rbegin(); it != step.entries.rend(); ++it) {
    Node* current = scene_->nodeByID(it->id);
    inverse.entries.push_back({it->id, current ? current->clone() : nullptr});
    if (!it->state) {
      if (current) scene_->removeNode(current);
    } else if (current) {
      current->copyFrom(*it->state);
    } else {
      scene_->addNode(it->state->clone());
    }
  }
  scene_->endBatch();
  restoring_ = false;
  std::reverse(inverse.entries.begin(), inverse.entries.end());
  return inverse;
}

bool UndoStack::undo() {
  if (undo_.empty() || depth_ > 0) return false;
  Step step = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back(apply(step));
  notify();
  return true;
}

bool UndoStack::redo() {
  if (redo_.empty() || depth_ > 0) return false;
  Step step = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back(apply(step));
  notify();
  return true;
}

void UndoStack::clear() {
  undo_.clear();
  redo_.clear();
  open_ = Step{};
  depth_ = 0;
  notify();
}

void UndoStack::notify() { scene_->InvokeEvent(Scene::UndoStackChangedEvent); }

UndoStep::UndoStep(Scene* scene, const std::string& label) : scene_(scene) {
  if (scene_) scene_->undoStack().beginStep(label);
}

UndoStep::~UndoStep() {
  if (scene_) scene_->undoStack().endStep();
}

void UndoStep::save(Node* node) {
  if (scene_) scene_->undoStack().saveState(node);
}

} // namespace hepatica
