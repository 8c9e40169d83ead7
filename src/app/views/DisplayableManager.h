#pragma once
// Displayable managers turn scene nodes of one kind into VTK props for one
// view and keep them up to date (Slicer's MRML displayable manager pattern).
// A DisplayableManagerGroup observes the scene for its view, routes
// add/remove/modify events (including those of display and transform
// nodes) to the managers, and defers everything during batch processing.
#include <functional>
#include <memory>
#include <vector>

#include <vtkSmartPointer.h>

#include "scene/Scene.h"

namespace hepatica {

class Node;
class Scene;

class DisplayableManager {
public:
  virtual ~DisplayableManager() = default;
  /// Whether this manager shows data nodes of this kind.
  virtual bool handles(Node* node) const = 0;
  virtual void addNode(Node* node) = 0;
  virtual void removeNode(Node* node) = 0;
  /// The node, its display node or its transform changed.
  virtual void updateNode(Node* node) = 0;
  /// Slice views: the slice plane moved. 3D views: unused.
  virtual void sliceChanged() {}
  /// Called before every render; cheap lazy work goes here.
  virtual void prepareRender() {}
};

class DisplayableManagerGroup {
public:
  explicit DisplayableManagerGroup(std::function<void()> requestRender);
  ~DisplayableManagerGroup();

  void addManager(std::unique_ptr<DisplayableManager> manager);
  void setScene(Scene* scene);
  Scene* scene() const { return scene_; }
  /// Drops every prop and re-creates them from the scene.
  void rebuild();
  void sliceChanged();
  void prepareRender();
  /// Called after any change was applied (e.g. to refresh view state).
  void setChangedCallback(std::function<void()> cb) { changed_ = std::move(cb); }

private:
  void onSceneEvent(vtkObject* caller, unsigned long event, void* callData);
  void dispatchAdd(Node* node);
  void dispatchRemove(Node* node);
  void dispatchModified(Node* node);
  void notify();

  std::vector<std::unique_ptr<DisplayableManager>> managers_;
  // Data nodes handed to managers; held so that a node removed while the
  // scene was batch processing is still alive when it is dispatched.
  std::vector<vtkSmartPointer<Node>> shown_;
  vtkSmartPointer<Scene> scene_;
  std::vector<unsigned long> tags_;
  std::function<void()> requestRender_;
  std::function<void()> changed_;
};

} // namespace hepatica
