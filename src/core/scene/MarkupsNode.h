#pragma once
// Point lists, open and closed curves and planes made of named control
// points (the data of Slicer's markups; stored as .mrk.json).
#include <array>
#include <string>
#include <vector>

#include "scene/DisplayableNode.h"
#include "scene/ImageGeometry.h"

namespace hepatica {

enum class PositionStatus { Undefined, Preview, Defined };
std::string toString(PositionStatus s);
PositionStatus positionStatusFromString(const std::string& s); // throws on unknown

struct ControlPoint {
  std::string id;
  std::string label;
  std::string description;
  std::string associatedNodeID;
  Vec3 position{0, 0, 0};                         // LPS mm
  std::array<double, 9> orientation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  bool selected = true;
  bool locked = false;
  bool visible = true;
  PositionStatus status = PositionStatus::Defined;
  bool operator==(const ControlPoint& o) const;
};

class MarkupsNode : public DisplayableNode {
  HEPATICA_NODE(MarkupsNode, DisplayableNode, "Markups")
  enum class Type { PointList, OpenCurve, ClosedCurve, Plane };

  void copyFrom(const Node& other) override;
  void writeProperties(nlohmann::json& out) const override;
  void readProperties(const nlohmann::json& in) override;
  vtkSmartPointer<DisplayNode> createDefaultDisplayNode() const override;

  Type type() const { return type_; }
  void setType(Type t);
  bool locked() const { return locked_; }
  void setLocked(bool on);
  /// Label of new points: "%N" = node name, "%d" = running number.
  const std::string& labelFormat() const { return labelFormat_; }
  void setLabelFormat(const std::string& f);
  /// Upper limit of control points (0 = unlimited; a plane has 3).
  int maximumPoints() const;

  int pointCount() const { return static_cast<int>(points_.size()); }
  const ControlPoint& point(int i) const { return points_.at(i); }
  const std::vector<ControlPoint>& points() const { return points_; }
  /// Adds a defined point with an automatic label; returns its index, or -1
  /// when the node is locked or full.
  int addPoint(const Vec3& lps, const std::string& label = {});
  int addControlPoint(const ControlPoint& p);
  void setPointPosition(int i, const Vec3& lps);
  void setPointLabel(int i, const std::string& label);
  void setPointLocked(int i, bool locked);
  void setPointStatus(int i, PositionStatus s);
  void removePoint(int i);
  void clearPoints();
  int pointIndexByLabel(const std::string& label) const;

  /// Total length of a curve's polyline (closed curves include the closing segment).
  double curveLength() const;

  static std::string typeName(Type t);            // Slicer names: Fiducial, Curve, ...
  static Type typeFromName(const std::string& n);  // throws on unknown

protected:
  MarkupsNode() = default;

private:
  std::string nextLabel();
  std::string nextPointID();

  Type type_ = Type::PointList;
  bool locked_ = false;
  std::string labelFormat_ = "%N-%d";
  std::vector<ControlPoint> points_;
  int labelCounter_ = 0;
  int idCounter_ = 0;
};

} // namespace hepatica
