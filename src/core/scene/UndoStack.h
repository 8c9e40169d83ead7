#pragma once
// Undo/redo of user edits by node snapshots.
//
// An edit opens a step, saves the state of each node before changing it and
// closes the step; nodes added or removed while a step is open are recorded
// automatically. Undo restores the snapshots (and removes/re-adds nodes);
// redo replays the states captured at undo time.
#include <deque>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

namespace hepatica {

class Node;
class Scene;

class UndoStack {
public:
  explicit UndoStack(Scene* scene) : scene_(scene) {}

  void beginStep(const std::string& label);
  void endStep();
  bool stepOpen() const { return depth_ > 0; }
  /// Snapshot of `node` as it is now, unless already saved in the open step.
  /// Outside a step, opens and closes a step of its own.
  void saveState(Node* node, const std::string& label = "Edit");
  /// The same with a snapshot made earlier by `node->clone()` while the node
  /// was as it is now (the caller guarantees it), so that copying a large
  /// node can happen while the user is idle rather than when an edit starts.
  void saveState(Node* node, vtkSmartPointer<Node> snapshot, const std::string& label = "Edit");

  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  std::string undoLabel() const { return canUndo() ? undo_.back().label : std::string(); }
  std::string redoLabel() const { return canRedo() ? redo_.back().label : std::string(); }
  bool undo();
  bool redo();
  void clear();
  size_t size() const { return undo_.size(); }
  void setMaximumSteps(size_t n) { maxSteps_ = n; }

  // Called by the scene.
  void recordAdd(Node* node);
  void recordRemove(Node* node);

private:
  struct Entry {
    std::string id;
    vtkSmartPointer<Node> state; // null: the node did not exist
  };
  struct Step {
    std::string label;
    std::vector<Entry> entries;
  };

  void record(Node* node, bool existed, vtkSmartPointer<Node> snapshot = nullptr);
  Step apply(const Step& step);
  void notify();

  Scene* scene_;
  std::deque<Step> undo_;
  std::deque<Step> redo_;
  Step open_;
  int depth_ = 0;
  bool restoring_ = false;
  size_t maxSteps_ = 50;
};

/// RAII undo step: `UndoStep step(scene, "Move point"); step.save(node);`
class UndoStep {
public:
  UndoStep(Scene* scene, const std::string& label);
  ~UndoStep();
  void save(Node* node);
  UndoStep(const UndoStep&) = delete;
  UndoStep& operator=(const UndoStep&) = delete;

private:
  Scene* scene_;
};

} // namespace hepatica
