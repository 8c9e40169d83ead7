#pragma once
// Undo/redo of user edits by node snapshots and by recorded changes.
//
// An edit opens a step, saves the state of each node before changing it and
// closes the step; nodes added or removed while a step is open are recorded
// automatically. Undo restores the snapshots (and removes/re-adds nodes);
// redo replays the states captured at undo time.
//
// A snapshot copies the whole node. An edit that touches a small part of a
// large node (a brush stroke on a 512x512x300 segmentation: 78.6 MB per
// copy) records an UndoChange instead, which holds only what changed and
// reverts or re-applies itself on the node. Undo walks a step's entries
// backwards and redo forwards, so snapshots and changes of the same node may
// follow each other in one step.
#include <cstddef>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

namespace hepatica {

class Node;
class Scene;

/// A change already made to one node that can be undone and redone on the
/// node itself. revert() is only called on the node as the change left it
/// and reapply() on the node as it was before (the stack guarantees that for
/// edits that all go through it).
class UndoChange {
public:
  virtual ~UndoChange() = default;
  /// Back to the state before the change; false (and nothing written) when
  /// the node does not fit the change (another type or grid).
  virtual bool revert(Node& node) const = 0;
  /// The change once more; false as for revert().
  virtual bool reapply(Node& node) const = 0;
  /// Memory held by the change.
  virtual size_t byteSize() const = 0;
};

class UndoStack {
public:
  explicit UndoStack(Scene* scene) : scene_(scene) {}

  void beginStep(const std::string& label);
  void endStep();
  bool stepOpen() const { return depth_ > 0; }
  /// Snapshot of `node` as it is now, unless already saved in the open step.
  /// Outside a step, opens and closes a step of its own.
  void saveState(Node* node, const std::string& label = "Edit");
  /// Records `change`, already made to `node`, in the open step (outside a
  /// step in a step of its own). A null change is ignored.
  void saveChange(Node* node, std::shared_ptr<const UndoChange> change, const std::string& label = "Edit");

  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  std::string undoLabel() const { return canUndo() ? undo_.back().label : std::string(); }
  std::string redoLabel() const { return canRedo() ? redo_.back().label : std::string(); }
  bool undo();
  bool redo();
  void clear();
  size_t size() const { return undo_.size(); }
  void setMaximumSteps(size_t n) { maxSteps_ = n; }
  /// Bytes held by the change entries of the next step to undo, and of all
  /// undo and redo steps (snapshot entries are not counted).
  size_t undoStepChangeBytes() const;
  size_t changeBytes() const;

  // Called by the scene.
  void recordAdd(Node* node);
  void recordRemove(Node* node);

private:
  struct Entry {
    std::string id;
    vtkSmartPointer<Node> state; // null: the node did not exist (unless change is set)
    std::shared_ptr<const UndoChange> change;
  };
  struct Step {
    std::string label;
    std::vector<Entry> entries;
  };

  void record(Node* node, bool existed);
  /// Undoes (entries backwards) or redoes (forwards) a step in place: each
  /// snapshot entry then holds the state it replaced.
  void apply(Step& step, bool undo);
  static size_t changeBytes(const Step& step);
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
