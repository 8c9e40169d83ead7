#pragma once
// The shared scene every module and view works on (modelled on vtkMRMLScene).
//
// Events (vtkCommand call data is the Node* concerned):
//   NodeAddedEvent, NodeAboutToBeRemovedEvent, NodeRemovedEvent,
//   NodeModifiedEvent (a node in the scene fired ModifiedEvent),
//   StartBatchProcessEvent / EndBatchProcessEvent (while loading; views
//   should defer work until the end), UndoStackChangedEvent, LayoutChangedEvent.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include "scene/Node.h"

namespace hepatica {

class UndoStack;

class Scene : public vtkObject {
public:
  static Scene* New();
  vtkTypeMacro(Scene, vtkObject);

  enum Event : unsigned long {
    NodeAddedEvent = vtkCommand::UserEvent + 100,
    NodeAboutToBeRemovedEvent,
    NodeRemovedEvent,
    NodeModifiedEvent,
    StartBatchProcessEvent,
    EndBatchProcessEvent,
    UndoStackChangedEvent,
    LayoutChangedEvent,
  };

  /// Adds a node; gives it a unique ID ("Volume1", ...) unless it already has
  /// one that is free in this scene. Returns the node.
  Node* addNode(Node* node);
  template <class T> T* addNew(const std::string& name = {}) {
    auto node = vtkSmartPointer<T>::New();
    if (!name.empty()) node->setName(name);
    addNode(node);
    return node;
  }
  /// Removes the node (and nothing else; see removeNodeAndDisplays()).
  void removeNode(Node* node);
  /// Removes the node and the display nodes it references.
  void removeNodeAndDisplays(Node* node);
  /// Removes every node and clears undo history.
  void clear();
  /// Replaces this scene's content by `other`'s nodes (IDs kept) and layout,
  /// leaving `other` empty; one batch, undo history cleared. Lets a scene be
  /// loaded off-line and swapped in only once loading has succeeded.
  void takeContentFrom(Scene& other);

  Node* nodeByID(const std::string& id) const;
  std::vector<Node*> nodes() const;
  std::vector<Node*> nodesByName(const std::string& name) const;
  template <class T> std::vector<T*> nodesOfType() const {
    std::vector<T*> out;
    for (Node* n : nodes())
      if (T* t = T::SafeDownCast(n)) out.push_back(t);
    return out;
  }
  size_t nodeCount() const { return order_.size(); }
  bool contains(const Node* node) const;
  /// Nodes holding a reference (any role, or the given role) to `target`.
  std::vector<Node*> referencingNodes(const Node* target, const std::string& role = {}) const;

  /// A name not yet used by any node, built from `base` ("Liver", "Liver_1", ...).
  std::string uniqueName(const std::string& base) const;

  // Batch processing (scene loading)
  void startBatch();
  void endBatch();
  bool isBatchProcessing() const { return batchDepth_ > 0; }

  UndoStack& undoStack() { return *undo_; }
  const UndoStack& undoStack() const { return *undo_; }

  /// The view layout ("conventional", "fourUp", "3dOnly", "singleSlice", ...);
  /// part of the saved scene like Slicer's layout node.
  const std::string& layout() const { return layout_; }
  void setLayout(const std::string& layout);

protected:
  Scene();
  ~Scene() override;

private:
  std::string nextID(const std::string& kind);
  void observe(Node* node);
  void unobserve(Node* node);
  void onNodeModified(vtkObject* caller, unsigned long, void*);

  std::vector<vtkSmartPointer<Node>> order_;
  std::map<std::string, Node*> byID_;
  std::map<Node*, unsigned long> observerTags_;
  std::map<std::string, int> idCounters_;
  std::unique_ptr<UndoStack> undo_;
  std::string layout_ = "conventional";
  int batchDepth_ = 0;

  Scene(const Scene&) = delete;
  void operator=(const Scene&) = delete;
};

} // namespace hepatica
