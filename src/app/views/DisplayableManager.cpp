#include "views/DisplayableManager.h"

#include <algorithm>

#include "scene/DisplayNode.h"
#include "scene/Scene.h"
#include "scene/TransformNode.h"

namespace hepatica {

DisplayableManagerGroup::DisplayableManagerGroup(std::function<void()> requestRender)
    : requestRender_(std::move(requestRender)) {}

DisplayableManagerGroup::~DisplayableManagerGroup() {
  // No per-node removal here: the view is going away and each manager's
  // destructor takes its props out of the renderer.
  if (scene_)
    for (unsigned long tag : tags_) scene_->RemoveObserver(tag);
}

void DisplayableManagerGroup::addManager(std::unique_ptr<DisplayableManager> manager) {
  managers_.push_back(std::move(manager));
}

void DisplayableManagerGroup::setScene(Scene* scene) {
  if (scene == scene_) return;
  if (scene_)
    for (unsigned long tag : tags_) scene_->RemoveObserver(tag);
  tags_.clear();
  for (vtkSmartPointer<Node> n : std::vector<vtkSmartPointer<Node>>(shown_)) dispatchRemove(n);
  scene_ = scene;
  if (scene_) {
    for (auto ev : {Scene::NodeAddedEvent, Scene::NodeRemovedEvent, Scene::NodeModifiedEvent,
                    Scene::EndBatchProcessEvent})
      tags_.push_back(scene_->AddObserver(ev, this, &DisplayableManagerGroup::onSceneEvent));
    rebuild();
  }
}

void DisplayableManagerGroup::rebuild() {
  for (vtkSmartPointer<Node> n : std::vector<vtkSmartPointer<Node>>(shown_)) dispatchRemove(n);
  if (scene_)
    for (Node* n : scene_->nodes()) dispatchAdd(n);
  notify();
}

void DisplayableManagerGroup::sliceChanged() {
  for (auto& m : managers_) m->sliceChanged();
}

void DisplayableManagerGroup::prepareRender() {
  for (auto& m : managers_) m->prepareRender();
}

void DisplayableManagerGroup::onSceneEvent(vtkObject*, unsigned long event, void* callData) {
  // While a scene loads, nodes arrive half-configured: wait for the end.
  if (event == Scene::EndBatchProcessEvent) {
    rebuild();
    return;
  }
  if (scene_->isBatchProcessing()) return;
  Node* node = static_cast<Node*>(callData);
  if (event == Scene::NodeAddedEvent) dispatchAdd(node);
  else if (event == Scene::NodeRemovedEvent) dispatchRemove(node);
  else dispatchModified(node);
  notify();
}

void DisplayableManagerGroup::dispatchAdd(Node* node) {
  if (!node || std::find(shown_.begin(), shown_.end(), node) != shown_.end()) return;
  for (auto& m : managers_)
    if (m->handles(node)) {
      m->addNode(node);
      if (std::find(shown_.begin(), shown_.end(), node) == shown_.end()) shown_.emplace_back(node);
    }
  // A display node added after its data node: the data may now be visible.
  if (DisplayNode::SafeDownCast(node)) dispatchModified(node);
}

void DisplayableManagerGroup::dispatchRemove(Node* node) {
  auto it = std::find(shown_.begin(), shown_.end(), node);
  if (it == shown_.end()) return;
  vtkSmartPointer<Node> keepAlive = *it;
  shown_.erase(it);
  for (auto& m : managers_)
    if (m->handles(node)) m->removeNode(node);
}

void DisplayableManagerGroup::dispatchModified(Node* node) {
  if (!node) return;
  const bool isDisplay = DisplayNode::SafeDownCast(node) != nullptr;
  const bool isTransform = TransformNode::SafeDownCast(node) != nullptr;
  for (Node* shown : std::vector<Node*>(shown_.begin(), shown_.end())) {
    bool affected = shown == node;
    // Display and transform nodes are referenced by their data nodes; a
    // transform change may come from anywhere up the chain, so refresh all.
    if (!affected && isDisplay)
      for (const auto& id : shown->referenceIDs(role::Display)) affected |= id == node->id();
    affected |= isTransform;
    if (!affected) continue;
    for (auto& m : managers_)
      if (m->handles(shown)) m->updateNode(shown);
  }
}

void DisplayableManagerGroup::notify() {
  if (changed_) changed_();
  if (requestRender_) requestRender_();
}

} // namespace hepatica
