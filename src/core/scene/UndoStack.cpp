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

void UndoStack::saveChange(Node* node, std::shared_ptr<const UndoChange> change, const std::string& label) {
  if (!node || !change || restoring_) return;
  bool own = depth_ == 0;
  if (own) beginStep(label);
  open_.entries.push_back({node->id(), nullptr, std::move(change)});
  if (own) endStep();
}

void UndoStack::recordAdd(Node* node) {
  if (depth_ > 0 && !restoring_) record(node, false);
}

void UndoStack::recordRemove(Node* node) {
  if (depth_ > 0 && !restoring_) record(node, true);
}

void UndoStack::record(Node* node, bool existed) {
  // The first snapshot in a step is the state before the step, or before
  // the step's first snapshot entry after a change entry: keep it.
  const std::string& id = node->id();
  bool known = std::any_of(open_.entries.begin(), open_.entries.end(),
                           [&](const Entry& e) { return !e.change && !id.empty() && e.id == id; });
  if (known) return;
  open_.entries.push_back({id, existed ? node->clone() : nullptr, nullptr});
}

void UndoStack::apply(Step& step, bool undo) {
  struct Restoring {
    UndoStack& u;
    explicit Restoring(UndoStack& s) : u(s) {
      u.restoring_ = true;
      u.scene_->startBatch();
    }
    ~Restoring() {
      u.scene_->endBatch();
      u.restoring_ = false;
    }
  } restoring(*this);
  auto visit = [&](Entry& e) {
    Node* current = scene_->nodeByID(e.id);
    if (e.change) {
      // A node gone without a step of its own (outside the stack) has
      // nothing left to change.
      if (current) undo ? e.change->revert(*current) : e.change->reapply(*current);
      return;
    }
    vtkSmartPointer<Node> now = current ? current->clone() : nullptr;
    if (!e.state) {
      if (current) scene_->removeNode(current);
    } else if (current) {
      current->copyFrom(*e.state);
    } else {
      scene_->addNode(e.state); // the stored copy becomes the node: nothing else holds it
    }
    e.state = now;
  };
  if (undo)
    std::for_each(step.entries.rbegin(), step.entries.rend(), visit);
  else
    std::for_each(step.entries.begin(), step.entries.end(), visit);
}

bool UndoStack::undo() {
  if (undo_.empty() || depth_ > 0) return false;
  Step step = std::move(undo_.back());
  undo_.pop_back();
  apply(step, true);
  redo_.push_back(std::move(step));
  notify();
  return true;
}

bool UndoStack::redo() {
  if (redo_.empty() || depth_ > 0) return false;
  Step step = std::move(redo_.back());
  redo_.pop_back();
  apply(step, false);
  undo_.push_back(std::move(step));
  notify();
  return true;
}

size_t UndoStack::changeBytes(const Step& step) {
  size_t bytes = 0;
  for (const Entry& e : step.entries)
    if (e.change) bytes += e.change->byteSize();
  return bytes;
}

size_t UndoStack::undoStepChangeBytes() const { return undo_.empty() ? 0 : changeBytes(undo_.back()); }

size_t UndoStack::changeBytes() const {
  size_t bytes = 0;
  for (const Step& s : undo_) bytes += changeBytes(s);
  for (const Step& s : redo_) bytes += changeBytes(s);
  return bytes;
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
