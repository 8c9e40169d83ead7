#pragma once
// Logic of the Models module (Qt-free): undoable edits of a model's display
// (colour, opacity, visibility, edges, slice intersections, scalar colouring)
// and mesh information (counts, bounds, area, enclosed volume).
#include <array>
#include <string>
#include <vector>

#include "scene/DisplayNode.h"

namespace hepatica {

class Scene;
class ModelNode;

struct ModelInfo {
  long long points = 0;
  long long cells = 0;
  std::array<double, 6> bounds{0, 0, 0, 0, 0, 0}; // LPS mm
  double surfaceArea = 0;   // mm²
  double volume = 0;        // mm³; only when closed
  bool closed = false;      // no boundary or non-manifold edges
  bool valid = false;       // false: no mesh
};

struct ScalarArray {
  std::string name;
  bool pointData = true;    // else cell data
  int components = 1;
  double range[2] = {0, 0};
};

class ModelsLogic {
public:
  explicit ModelsLogic(Scene* scene) : scene_(scene) {}
  Scene* scene() const { return scene_; }

  static ModelInfo info(const ModelNode* model);
  /// Point arrays first, then cell arrays (only those with a name).
  static std::vector<ScalarArray> scalarArrays(const ModelNode* model);
  static const std::vector<std::string>& colorMaps();

  // Undoable; false when nothing changed.
  bool setColor(ModelNode* model, const Color& color);
  bool setOpacity(ModelNode* model, double opacity);
  bool setVisible(ModelNode* model, bool visible);
  bool setEdgesVisible(ModelNode* model, bool on);
  bool setSliceIntersectionVisible(ModelNode* model, bool on);
  /// Colour by an array ("" = solid colour) with a colour map and range
  /// (lo > hi: the array's data range).
  bool setScalarColoring(ModelNode* model, const std::string& array, const std::string& colorMap, double lo,
                         double hi);
  /// Groups edits until endInteraction() into one undo step (slider drags, colour dialogs).
  void beginInteraction(ModelNode* model, const std::string& label);
  void endInteraction();

private:
  template <class Change> bool edit(ModelNode* model, const std::string& label, Change change);

  Scene* scene_;
  int interactionDepth_ = 0;
};

} // namespace hepatica
