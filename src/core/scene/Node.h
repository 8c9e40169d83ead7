#pragma once
// Base of every scene node (modelled on Slicer's vtkMRMLNode).
//
// A node has a scene-unique ID, a name, free-form string attributes and
// role-named references to other nodes ("display", "segmentationOf", ...).
// Changes are announced with vtkCommand::ModifiedEvent; between
// StartModify() and EndModify() they are collected into a single event.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

namespace hepatica {

class Scene;

namespace role {
// Reference roles used across the application.
inline constexpr const char* Display = "display";
inline constexpr const char* Transform = "transform";
inline constexpr const char* ReferenceVolume = "referenceVolume";   // segmentation/markups of a volume
inline constexpr const char* LandmarksOf = "landmarksOf";           // markups of a model
inline constexpr const char* SegmentationOf = "segmentationOf";     // segmentation of a volume
} // namespace role

class Node : public vtkObject {
public:
  vtkAbstractTypeMacro(Node, vtkObject);

  /// Short type name used in IDs and scene files: "Volume", "Model", ...
  virtual std::string kind() const = 0;
  /// A new, empty node of the same concrete class.
  virtual vtkSmartPointer<Node> createEmpty() const = 0;
  /// Deep copy of everything but the ID and the scene: data, name,
  /// attributes, references and properties.
  virtual void copyFrom(const Node& other);
  /// A deep copy (with the same ID) detached from any scene; used for undo.
  vtkSmartPointer<Node> clone() const;

  const std::string& id() const { return id_; }
  /// Sets the ID of a node that is not in a scene, so that loading a saved
  /// scene keeps the saved IDs (Scene::addNode keeps a free ID).
  /// Throws std::logic_error when the node is in a scene.
  void setID(const std::string& id);
  const std::string& name() const { return name_; }
  void setName(const std::string& name);

  Scene* scene() const { return scene_; }

  // Attributes
  void setAttribute(const std::string& key, const std::string& value);
  void removeAttribute(const std::string& key);
  std::string attribute(const std::string& key, const std::string& fallback = {}) const;
  bool hasAttribute(const std::string& key) const { return attributes_.count(key) > 0; }
  const std::map<std::string, std::string>& attributes() const { return attributes_; }

  // References (by ID, resolved through the scene)
  void setReference(const std::string& role, const std::string& nodeID);
  void addReference(const std::string& role, const std::string& nodeID);
  void removeReference(const std::string& role, const std::string& nodeID);
  void clearReferences(const std::string& role);
  std::string referenceID(const std::string& role) const;
  std::vector<std::string> referenceIDs(const std::string& role) const;
  const std::map<std::string, std::vector<std::string>>& references() const { return references_; }
  /// First referenced node with this role, or nullptr (no scene / dangling ID).
  Node* referencedNode(const std::string& role) const;
  template <class T> T* referenced(const std::string& role) const {
    return T::SafeDownCast(referencedNode(role));
  }

  /// Batches modifications: one ModifiedEvent at the outermost EndModify()
  /// when anything changed in between. Returns the previous nesting depth.
  int StartModify();
  int EndModify(int previous);
  void Modified() override;

  /// Node-specific properties (not bulk data) to and from the scene file.
  virtual void writeProperties(nlohmann::json& out) const;
  virtual void readProperties(const nlohmann::json& in);

  /// Whether the node is hidden from the data tree (display nodes etc.).
  bool hideFromEditors() const { return hideFromEditors_; }
  void setHideFromEditors(bool hide);

protected:
  Node() = default;
  ~Node() override = default;

private:
  friend class Scene;
  std::string id_;
  std::string name_;
  Scene* scene_ = nullptr;
  std::map<std::string, std::string> attributes_;
  std::map<std::string, std::vector<std::string>> references_;
  int modifyDepth_ = 0;
  bool modifiedWhileBatched_ = false;
  bool hideFromEditors_ = false;

  Node(const Node&) = delete;
  void operator=(const Node&) = delete;
};

/// RAII StartModify/EndModify.
class ModifyScope {
public:
  explicit ModifyScope(Node* node) : node_(node), previous_(node ? node->StartModify() : 0) {}
  ~ModifyScope() { if (node_) node_->EndModify(previous_); }
  ModifyScope(const ModifyScope&) = delete;
  ModifyScope& operator=(const ModifyScope&) = delete;

private:
  Node* node_;
  int previous_;
};

} // namespace hepatica

/// Declares the boilerplate of a concrete node class.
#define HEPATICA_NODE(ClassName, Superclass, KindString)                         \
public:                                                                          \
  static ClassName* New();                                                       \
  vtkTypeMacro(ClassName, Superclass);                                           \
  std::string kind() const override { return KindString; }                       \
  vtkSmartPointer<::hepatica::Node> createEmpty() const override {               \
    return vtkSmartPointer<ClassName>::Take(ClassName::New());                   \
  }
