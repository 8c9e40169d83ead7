#include "scene/Scene.h"

#include <algorithm>

#include <vtkObjectFactory.h>

#include "scene/UndoStack.h"

namespace hepatica {

vtkStandardNewMacro(Scene);

Scene::Scene() : undo_(std::make_unique<UndoStack>(this)) {}

Scene::~Scene() {
  for (auto& n : order_) {
    unobserve(n);
    n->scene_ = nullptr;
  }
}

std::string Scene::nextID(const std::string& kind) {
  int& counter = idCounters_[kind];
  std::string id;
  do {
    id = kind + std::to_string(++counter);
  } while (byID_.count(id));
  return id;
}

Node* Scene::addNode(Node* node) {
  if (!node || contains(node)) return node;
  if (node->scene_ && node->scene_ != this) node->scene_->removeNode(node);
  if (node->id_.empty() || byID_.count(node->id_)) node->id_ = nextID(node->kind());
  if (node->name_.empty()) node->name_ = uniqueName(node->kind());
  undo_->recordAdd(node);
  node->scene_ = this;
  order_.emplace_back(node);
  byID_[node->id_] = node;
  observe(node);
  InvokeEvent(NodeAddedEvent, node);
  Modified();
  return node;
}

void Scene::removeNode(Node* node) {
  if (!contains(node)) return;
  vtkSmartPointer<Node> keepAlive = node;
  undo_->recordRemove(node);
  InvokeEvent(NodeAboutToBeRemovedEvent, node);
  unobserve(node);
  byID_.erase(node->id_);
  order_.erase(std::find(order_.begin(), order_.end(), keepAlive));
  node->scene_ = nullptr;
  InvokeEvent(NodeRemovedEvent, node);
  Modified();
}

void Scene::removeNodeAndDisplays(Node* node) {
  if (!contains(node)) return;
  std::vector<std::string> displays = node->referenceIDs(role::Display);
  removeNode(node);
  for (const auto& id : displays)
    if (Node* d = nodeByID(id); d && referencingNodes(d).empty()) removeNode(d);
}

void Scene::clear() {
  startBatch();
  while (!order_.empty()) removeNode(order_.back());
  endBatch();
  undo_->clear();
  idCounters_.clear();
}

void Scene::takeContentFrom(Scene& other) {
  if (&other == this) return;
  startBatch();
  clear();
  std::vector<vtkSmartPointer<Node>> moved(other.order_.begin(), other.order_.end());
  other.clear();
  for (auto& n : moved) addNode(n); // IDs are free here, so they are kept
  setLayout(other.layout_);
  endBatch();
  undo_->clear();
}

Node* Scene::nodeByID(const std::string& id) const {
  auto it = byID_.find(id);
  return it == byID_.end() ? nullptr : it->second;
}

std::vector<Node*> Scene::nodes() const {
  std::vector<Node*> out;
  out.reserve(order_.size());
  for (auto& n : order_) out.push_back(n);
  return out;
}

std::vector<Node*> Scene::nodesByName(const std::string& name) const {
  std::vector<Node*> out;
  for (auto& n : order_)
    if (n->name() == name) out.push_back(n);
  return out;
}

bool Scene::contains(const Node* node) const {
  return node && node->scene_ == this && byID_.count(node->id_) && byID_.at(node->id_) == node;
}

std::vector<Node*> Scene::referencingNodes(const Node* target, const std::string& role) const {
  std::vector<Node*> out;
  if (!target) return out;
  for (auto& n : order_) {
    for (const auto& [r, ids] : n->references()) {
      if (!role.empty() && r != role) continue;
      if (std::find(ids.begin(), ids.end(), target->id()) != ids.end()) {
        out.push_back(n);
        break;
      }
    }
  }
  return out;
}

std::string Scene::uniqueName(const std::string& base) const {
  auto used = [this](const std::string& name) {
    return std::any_of(order_.begin(), order_.end(), [&](auto& n) { return n->name() == name; });
  };
  if (!used(base)) return base;
  for (int i = 1;; ++i) {
    std::string candidate = base + "_" + std::to_string(i);
    if (!used(candidate)) return candidate;
  }
}

void Scene::startBatch() {
  if (batchDepth_++ == 0) InvokeEvent(StartBatchProcessEvent);
}

void Scene::endBatch() {
  if (batchDepth_ == 0) return;
  if (--batchDepth_ == 0) InvokeEvent(EndBatchProcessEvent);
}

void Scene::setLayout(const std::string& layout) {
  if (layout == layout_) return;
  layout_ = layout;
  InvokeEvent(LayoutChangedEvent);
  Modified();
}

void Scene::observe(Node* node) {
  observerTags_[node] = node->AddObserver(vtkCommand::ModifiedEvent, this, &Scene::onNodeModified);
}

void Scene::unobserve(Node* node) {
  auto it = observerTags_.find(node);
  if (it == observerTags_.end()) return;
  node->RemoveObserver(it->second);
  observerTags_.erase(it);
}

void Scene::onNodeModified(vtkObject* caller, unsigned long, void*) {
  InvokeEvent(NodeModifiedEvent, caller);
}

} // namespace hepatica
