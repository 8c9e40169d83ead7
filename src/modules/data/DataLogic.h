#pragma once
// Logic of the Data module (Qt-free): which nodes the data tree shows and
// the undoable edits it offers (rename, delete, visibility), plus saving a
// node to a file with the writer matching its kind.
#include <string>
#include <vector>

namespace hepatica {

class Node;
class Scene;
class DisplayNode;

class DataLogic {
public:
  explicit DataLogic(Scene* scene) : scene_(scene) {}
  Scene* scene() const { return scene_; }

  /// Nodes the user cares about: not hideFromEditors(), in scene order.
  std::vector<Node*> editableNodes() const;
  static bool isEditable(const Node* node);
  /// Group shown in the tree: "Volumes", "Segmentations", "Models",
  /// "Markups", "Transforms" or "Other".
  static std::string groupOf(const Node* node);
  static const std::vector<std::string>& groupOrder();

  /// Undoable; false when nothing changed (empty or same name).
  bool renameNode(Node* node, const std::string& name);
  /// Removes the nodes and their display nodes in one undo step.
  void deleteNodes(const std::vector<Node*>& nodes);
  /// Visibility of the node's display node; nodes without one count as visible.
  static bool isVisible(const Node* node);
  static bool hasVisibility(const Node* node);
  /// Undoable; creates the display node when missing.
  bool setVisible(Node* node, bool visible);

  /// File extensions the node can be saved as, preferred first (".nrrd", ...).
  static std::vector<std::string> saveExtensions(const Node* node);
  /// Writes the node; throws io::IOError (or std::runtime_error) with the
  /// path and the reason.
  static void saveNode(const Node* node, const std::string& path);

private:
  Scene* scene_;
};

} // namespace hepatica
