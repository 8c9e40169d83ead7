#include "scene/Node.h"

#include <algorithm>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "scene/Scene.h"

namespace hepatica {

void Node::copyFrom(const Node& other) {
  ModifyScope batch(this);
  name_ = other.name_;
  attributes_ = other.attributes_;
  references_ = other.references_;
  hideFromEditors_ = other.hideFromEditors_;
  Modified();
}

vtkSmartPointer<Node> Node::clone() const {
  vtkSmartPointer<Node> copy = createEmpty();
  copy->copyFrom(*this);
  copy->id_ = id_;
  return copy;
}

void Node::setID(const std::string& id) {
  if (scene_) throw std::logic_error("cannot change the ID of node " + id_ + " while it is in a scene");
  id_ = id;
}

void Node::setName(const std::string& name) {
  if (name == name_) return;
  name_ = name;
  Modified();
}

void Node::setAttribute(const std::string& key, const std::string& value) {
  auto it = attributes_.find(key);
  if (it != attributes_.end() && it->second == value) return;
  attributes_[key] = value;
  Modified();
}

void Node::removeAttribute(const std::string& key) {
  if (attributes_.erase(key)) Modified();
}

std::string Node::attribute(const std::string& key, const std::string& fallback) const {
  auto it = attributes_.find(key);
  return it == attributes_.end() ? fallback : it->second;
}

void Node::setReference(const std::string& role, const std::string& nodeID) {
  std::vector<std::string> ids;
  if (!nodeID.empty()) ids.push_back(nodeID);
  auto it = references_.find(role);
  if (it != references_.end() && it->second == ids) return;
  if (ids.empty()) references_.erase(role);
  else references_[role] = ids;
  Modified();
}

void Node::addReference(const std::string& role, const std::string& nodeID) {
  if (nodeID.empty()) return;
  auto& ids = references_[role];
  if (std::find(ids.begin(), ids.end(), nodeID) != ids.end()) return;
  ids.push_back(nodeID);
  Modified();
}

void Node::removeReference(const std::string& role, const std::string& nodeID) {
  auto it = references_.find(role);
  if (it == references_.end()) return;
  auto& ids = it->second;
  auto pos = std::find(ids.begin(), ids.end(), nodeID);
  if (pos == ids.end()) return;
  ids.erase(pos);
  if (ids.empty()) references_.erase(it);
  Modified();
}

void Node::clearReferences(const std::string& role) {
  if (references_.erase(role)) Modified();
}

std::string Node::referenceID(const std::string& role) const {
  auto it = references_.find(role);
  return (it == references_.end() || it->second.empty()) ? std::string() : it->second.front();
}

std::vector<std::string> Node::referenceIDs(const std::string& role) const {
  auto it = references_.find(role);
  return it == references_.end() ? std::vector<std::string>{} : it->second;
}

Node* Node::referencedNode(const std::string& role) const {
  if (!scene_) return nullptr;
  std::string id = referenceID(role);
  return id.empty() ? nullptr : scene_->nodeByID(id);
}

int Node::StartModify() { return modifyDepth_++; }

int Node::EndModify(int previous) {
  modifyDepth_ = previous;
  if (modifyDepth_ == 0 && modifiedWhileBatched_) {
    modifiedWhileBatched_ = false;
    vtkObject::Modified();
  }
  return modifyDepth_;
}

void Node::Modified() {
  if (modifyDepth_ > 0) {
    modifiedWhileBatched_ = true;
    return;
  }
  vtkObject::Modified();
}

void Node::setHideFromEditors(bool hide) {
  if (hide == hideFromEditors_) return;
  hideFromEditors_ = hide;
  Modified();
}

void Node::writeProperties(nlohmann::json& out) const {
  out["id"] = id_;
  out["kind"] = kind();
  out["name"] = name_;
  if (!attributes_.empty()) out["attributes"] = attributes_;
  if (!references_.empty()) out["references"] = references_;
  if (hideFromEditors_) out["hideFromEditors"] = true;
}

void Node::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  name_ = in.value("name", std::string());
  attributes_ = in.value("attributes", std::map<std::string, std::string>{});
  references_ = in.value("references", std::map<std::string, std::vector<std::string>>{});
  hideFromEditors_ = in.value("hideFromEditors", false);
  Modified();
}

} // namespace hepatica
