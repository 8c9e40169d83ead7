#include "scene/DisplayNode.h"

#include <nlohmann/json.hpp>
#include <vtkObjectFactory.h>

namespace hepatica {

vtkStandardNewMacro(VolumeDisplayNode);
vtkStandardNewMacro(ModelDisplayNode);
vtkStandardNewMacro(SegmentationDisplayNode);
vtkStandardNewMacro(MarkupsDisplayNode);

namespace {
template <class T> void assign(Node* node, T& field, const T& value) {
  if (field == value) return;
  field = value;
  node->Modified();
}
} // namespace

// --- DisplayNode ---------------------------------------------------------
void DisplayNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  Node::copyFrom(other);
  if (auto* o = DisplayNode::SafeDownCast(const_cast<Node*>(&other))) {
    color_ = o->color_;
    opacity_ = o->opacity_;
    visible_ = o->visible_;
    views_ = o->views_;
  }
}
void DisplayNode::setColor(const Color& c) { assign(this, color_, c); }
void DisplayNode::setOpacity(double o) { assign(this, opacity_, o); }
void DisplayNode::setVisible(bool v) { assign(this, visible_, v); }
void DisplayNode::setViewNames(const std::set<std::string>& v) { assign(this, views_, v); }
void DisplayNode::writeProperties(nlohmann::json& out) const {
  Node::writeProperties(out);
  out["color"] = color_;
  out["opacity"] = opacity_;
  out["visible"] = visible_;
  if (!views_.empty()) out["views"] = views_;
}
void DisplayNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  Node::readProperties(in);
  color_ = in.value("color", color_);
  opacity_ = in.value("opacity", opacity_);
  visible_ = in.value("visible", visible_);
  views_ = in.value("views", std::set<std::string>{});
}

// --- VolumeDisplayNode ---------------------------------------------------
void VolumeDisplayNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  DisplayNode::copyFrom(other);
  if (auto* o = VolumeDisplayNode::SafeDownCast(const_cast<Node*>(&other))) {
    window_ = o->window_;
    level_ = o->level_;
    colorMap_ = o->colorMap_;
    interpolate_ = o->interpolate_;
  }
}
void VolumeDisplayNode::setWindowLevel(double window, double level) {
  if (window == window_ && level == level_) return;
  window_ = window > 1e-6 ? window : 1e-6;
  level_ = level;
  Modified();
}
void VolumeDisplayNode::setColorMap(const std::string& n) { assign(this, colorMap_, n); }
void VolumeDisplayNode::setInterpolate(bool on) { assign(this, interpolate_, on); }
void VolumeDisplayNode::writeProperties(nlohmann::json& out) const {
  DisplayNode::writeProperties(out);
  out["window"] = window_;
  out["level"] = level_;
  out["colorMap"] = colorMap_;
  out["interpolate"] = interpolate_;
}
void VolumeDisplayNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  DisplayNode::readProperties(in);
  window_ = in.value("window", window_);
  level_ = in.value("level", level_);
  colorMap_ = in.value("colorMap", colorMap_);
  interpolate_ = in.value("interpolate", interpolate_);
}

// --- ModelDisplayNode ----------------------------------------------------
void ModelDisplayNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  DisplayNode::copyFrom(other);
  if (auto* o = ModelDisplayNode::SafeDownCast(const_cast<Node*>(&other))) {
    activeScalars_ = o->activeScalars_;
    colorMap_ = o->colorMap_;
    scalarRange_ = o->scalarRange_;
    edges_ = o->edges_;
    sliceIntersection_ = o->sliceIntersection_;
    scalarBar_ = o->scalarBar_;
    scalarBarTitle_ = o->scalarBarTitle_;
  }
}
void ModelDisplayNode::setActiveScalars(const std::string& n) { assign(this, activeScalars_, n); }
void ModelDisplayNode::setColorMap(const std::string& n) { assign(this, colorMap_, n); }
void ModelDisplayNode::setScalarRange(double lo, double hi) {
  assign(this, scalarRange_, std::array<double, 2>{lo, hi});
}
void ModelDisplayNode::setEdgesVisible(bool on) { assign(this, edges_, on); }
void ModelDisplayNode::setSliceIntersectionVisible(bool on) { assign(this, sliceIntersection_, on); }
void ModelDisplayNode::setScalarBarVisible(bool on) { assign(this, scalarBar_, on); }
void ModelDisplayNode::setScalarBarTitle(const std::string& t) { assign(this, scalarBarTitle_, t); }
void ModelDisplayNode::writeProperties(nlohmann::json& out) const {
  DisplayNode::writeProperties(out);
  out["activeScalars"] = activeScalars_;
  out["colorMap"] = colorMap_;
  out["scalarRange"] = scalarRange_;
  out["edgesVisible"] = edges_;
  out["sliceIntersectionVisible"] = sliceIntersection_;
  out["scalarBarVisible"] = scalarBar_;
  out["scalarBarTitle"] = scalarBarTitle_;
}
void ModelDisplayNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  DisplayNode::readProperties(in);
  activeScalars_ = in.value("activeScalars", activeScalars_);
  colorMap_ = in.value("colorMap", colorMap_);
  scalarRange_ = in.value("scalarRange", scalarRange_);
  edges_ = in.value("edgesVisible", edges_);
  sliceIntersection_ = in.value("sliceIntersectionVisible", sliceIntersection_);
  scalarBar_ = in.value("scalarBarVisible", scalarBar_);
  scalarBarTitle_ = in.value("scalarBarTitle", scalarBarTitle_);
}

// --- SegmentationDisplayNode ---------------------------------------------
void SegmentationDisplayNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  DisplayNode::copyFrom(other);
  if (auto* o = SegmentationDisplayNode::SafeDownCast(const_cast<Node*>(&other))) {
    fill2D_ = o->fill2D_;
    outline2D_ = o->outline2D_;
    visible3D_ = o->visible3D_;
    fillOpacity2D_ = o->fillOpacity2D_;
  }
}
void SegmentationDisplayNode::setFill2D(bool on) { assign(this, fill2D_, on); }
void SegmentationDisplayNode::setOutline2D(bool on) { assign(this, outline2D_, on); }
void SegmentationDisplayNode::setFillOpacity2D(double o) { assign(this, fillOpacity2D_, o); }
void SegmentationDisplayNode::setVisible3D(bool on) { assign(this, visible3D_, on); }
void SegmentationDisplayNode::writeProperties(nlohmann::json& out) const {
  DisplayNode::writeProperties(out);
  out["fill2D"] = fill2D_;
  out["outline2D"] = outline2D_;
  out["fillOpacity2D"] = fillOpacity2D_;
  out["visible3D"] = visible3D_;
}
void SegmentationDisplayNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  DisplayNode::readProperties(in);
  fill2D_ = in.value("fill2D", fill2D_);
  outline2D_ = in.value("outline2D", outline2D_);
  fillOpacity2D_ = in.value("fillOpacity2D", fillOpacity2D_);
  visible3D_ = in.value("visible3D", visible3D_);
}

// --- MarkupsDisplayNode --------------------------------------------------
void MarkupsDisplayNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  DisplayNode::copyFrom(other);
  if (auto* o = MarkupsDisplayNode::SafeDownCast(const_cast<Node*>(&other))) {
    glyphSize_ = o->glyphSize_;
    labels_ = o->labels_;
    selectedColor_ = o->selectedColor_;
  }
}
void MarkupsDisplayNode::setGlyphSize(double mm) { assign(this, glyphSize_, mm); }
void MarkupsDisplayNode::setLabelsVisible(bool on) { assign(this, labels_, on); }
void MarkupsDisplayNode::writeProperties(nlohmann::json& out) const {
  DisplayNode::writeProperties(out);
  out["glyphSize"] = glyphSize_;
  out["labelsVisible"] = labels_;
  out["selectedColor"] = selectedColor_;
}
void MarkupsDisplayNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  DisplayNode::readProperties(in);
  glyphSize_ = in.value("glyphSize", glyphSize_);
  labels_ = in.value("labelsVisible", labels_);
  selectedColor_ = in.value("selectedColor", selectedColor_);
}

} // namespace hepatica
