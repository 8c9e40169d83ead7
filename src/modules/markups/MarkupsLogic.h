#pragma once
// Logic of the Markups module (Qt-free), reusable by any module that places
// points (seeds, landmarks, resection planes): creating markups nodes and
// undoable control-point edits. Every edit that changes something is one
// undo step; refused edits (locked node or point, full plane) change nothing
// and leave no step.
#include <string>
#include <vector>

#include "scene/ImageGeometry.h"
#include "scene/MarkupsNode.h"

namespace hepatica {

class Scene;

class MarkupsLogic {
public:
  explicit MarkupsLogic(Scene* scene) : scene_(scene) {}
  Scene* scene() const { return scene_; }

  /// Adds a markups node of `type` (name: `name`, or "Points"/"Curve"/
  /// "ClosedCurve"/"Plane" made unique) with its display node, undoable, and
  /// makes it the active node.
  MarkupsNode* createMarkups(MarkupsNode::Type type, const std::string& name = {});
  static std::string defaultName(MarkupsNode::Type type);

  /// The node placed points go to (not part of the undo history).
  MarkupsNode* activeMarkups() const;
  void setActiveMarkups(MarkupsNode* node);

  /// Returns the new point's index, or -1 when the node is locked or full.
  int addPoint(MarkupsNode* node, const Vec3& lps, const std::string& label = {});
  int addControlPoint(MarkupsNode* node, const ControlPoint& point);
  /// False when the node or the point is locked, or the index is invalid.
  bool movePoint(MarkupsNode* node, int index, const Vec3& lps);
  /// Removes the valid, unlocked points among `indices` (a locked node
  /// refuses all). Returns how many were removed.
  int removePoints(MarkupsNode* node, std::vector<int> indices);
  bool renamePoint(MarkupsNode* node, int index, const std::string& label);
  bool renameMarkups(MarkupsNode* node, const std::string& name);
  bool setLocked(MarkupsNode* node, bool locked);
  bool setPointLocked(MarkupsNode* node, int index, bool locked);

  /// Writes the nodes as .mrk.json (or one node as .csv); throws io::IOError.
  static void save(const std::vector<MarkupsNode*>& nodes, const std::string& path);

  static Vec3 lpsToRas(const Vec3& lps) { return {-lps[0], -lps[1], lps[2]}; }
  static Vec3 rasToLps(const Vec3& ras) { return {-ras[0], -ras[1], ras[2]}; }
  // World points go into a node's coordinates with worldPointToNode
  // (scene/TransformNode.h) before addPoint/movePoint.

private:
  static bool validIndex(const MarkupsNode* node, int index);

  Scene* scene_;
  std::string activeID_;
};

} // namespace hepatica
