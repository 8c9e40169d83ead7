#pragma once
// Display properties, kept apart from data (as in Slicer) so that one data
// node can be shown differently in different views.
#include <array>
#include <set>
#include <string>

#include "scene/Node.h"

namespace hepatica {

using Color = std::array<double, 3>;

class DisplayNode : public Node {
public:
  vtkAbstractTypeMacro(DisplayNode, Node);
  void copyFrom(const Node& other) override;
  void writeProperties(nlohmann::json& out) const override;
  void readProperties(const nlohmann::json& in) override;

  const Color& color() const { return color_; }
  void setColor(const Color& c);
  double opacity() const { return opacity_; }
  void setOpacity(double o);
  bool visible() const { return visible_; }
  void setVisible(bool v);
  /// Views the node is shown in ("axial", "sagittal", "coronal", "3d");
  /// empty means every view.
  const std::set<std::string>& viewNames() const { return views_; }
  void setViewNames(const std::set<std::string>& views);
  bool visibleIn(const std::string& view) const {
    return visible_ && (views_.empty() || views_.count(view) > 0);
  }

protected:
  DisplayNode() { setHideFromEditors(true); }

private:
  Color color_{0.9, 0.6, 0.4};
  double opacity_ = 1.0;
  bool visible_ = true;
  std::set<std::string> views_;
};

class VolumeDisplayNode : public DisplayNode {
  HEPATICA_NODE(VolumeDisplayNode, DisplayNode, "VolumeDisplay")
  void copyFrom(const Node& other) override;
  void writeProperties(nlohmann::json& out) const override;
  void readProperties(const nlohmann::json& in) override;

  double window() const { return window_; }
  double level() const { return level_; }
  void setWindowLevel(double window, double level);
  /// "grey", "hot", "rainbow", "viridis"
  const std::string& colorMap() const { return colorMap_; }
  void setColorMap(const std::string& name);
  bool interpolate() const { return interpolate_; }
  void setInterpolate(bool on);

private:
  double window_ = 400.0, level_ = 40.0;
  std::string colorMap_ = "grey";
  bool interpolate_ = true;
};

class ModelDisplayNode : public DisplayNode {
  HEPATICA_NODE(ModelDisplayNode, DisplayNode, "ModelDisplay")
  void copyFrom(const Node& other) override;
  void writeProperties(nlohmann::json& out) const override;
  void readProperties(const nlohmann::json& in) override;

  /// Point or cell array used for colouring; empty = solid colour.
  const std::string& activeScalars() const { return activeScalars_; }
  void setActiveScalars(const std::string& name);
  const std::string& colorMap() const { return colorMap_; }
  void setColorMap(const std::string& name);
  /// Scalar range for colouring; min > max means the data range.
  std::array<double, 2> scalarRange() const { return scalarRange_; }
  void setScalarRange(double lo, double hi);
  bool edgesVisible() const { return edges_; }
  void setEdgesVisible(bool on);
  /// Whether the model's intersection with the slice planes is drawn.
  bool sliceIntersectionVisible() const { return sliceIntersection_; }
  void setSliceIntersectionVisible(bool on);
  /// A colour bar of the active scalars in the 3D view, titled (e.g. "mm").
  bool scalarBarVisible() const { return scalarBar_; }
  void setScalarBarVisible(bool on);
  const std::string& scalarBarTitle() const { return scalarBarTitle_; }
  void setScalarBarTitle(const std::string& title);

private:
  bool scalarBar_ = false;
  std::string scalarBarTitle_;
  std::string activeScalars_;
  std::string colorMap_ = "rainbow";
  std::array<double, 2> scalarRange_{1.0, 0.0};
  bool edges_ = false;
  bool sliceIntersection_ = true;
};

class SegmentationDisplayNode : public DisplayNode {
  HEPATICA_NODE(SegmentationDisplayNode, DisplayNode, "SegmentationDisplay")
  void copyFrom(const Node& other) override;
  void writeProperties(nlohmann::json& out) const override;
  void readProperties(const nlohmann::json& in) override;

  /// Slice views: filled regions with opacity, outlines, or both.
  bool fill2D() const { return fill2D_; }
  bool outline2D() const { return outline2D_; }
  double fillOpacity2D() const { return fillOpacity2D_; }
  void setFill2D(bool on);
  void setOutline2D(bool on);
  void setFillOpacity2D(double o);
  /// 3D view: segment surfaces.
  bool visible3D() const { return visible3D_; }
  void setVisible3D(bool on);

private:
  bool fill2D_ = true, outline2D_ = true, visible3D_ = true;
  double fillOpacity2D_ = 0.4;
};

class MarkupsDisplayNode : public DisplayNode {
  HEPATICA_NODE(MarkupsDisplayNode, DisplayNode, "MarkupsDisplay")
  void copyFrom(const Node& other) override;
  void writeProperties(nlohmann::json& out) const override;
  void readProperties(const nlohmann::json& in) override;

  /// Glyph diameter in mm.
  double glyphSize() const { return glyphSize_; }
  void setGlyphSize(double mm);
  bool labelsVisible() const { return labels_; }
  void setLabelsVisible(bool on);
  const Color& selectedColor() const { return selectedColor_; }

private:
  double glyphSize_ = 4.0;
  bool labels_ = true;
  Color selectedColor_{1.0, 0.5, 0.5};
};

} // namespace hepatica
