#include "scene/MarkupsNode.h"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <vtkObjectFactory.h>

namespace hepatica {

vtkStandardNewMacro(MarkupsNode);

std::string toString(PositionStatus s) {
  switch (s) {
  case PositionStatus::Undefined: return "undefined";
  case PositionStatus::Preview: return "preview";
  case PositionStatus::Defined: return "defined";
  }
  return "defined";
}

PositionStatus positionStatusFromString(const std::string& s) {
  if (s == "undefined") return PositionStatus::Undefined;
  if (s == "preview") return PositionStatus::Preview;
  if (s == "defined") return PositionStatus::Defined;
  throw std::invalid_argument("unknown position status '" + s + "'");
}

bool ControlPoint::operator==(const ControlPoint& o) const {
  return id == o.id && label == o.label && description == o.description &&
         associatedNodeID == o.associatedNodeID && position == o.position && orientation == o.orientation &&
         selected == o.selected && locked == o.locked && visible == o.visible && status == o.status;
}

std::string MarkupsNode::typeName(Type t) {
  switch (t) {
  case Type::PointList: return "Fiducial";
  case Type::OpenCurve: return "Curve";
  case Type::ClosedCurve: return "ClosedCurve";
  case Type::Plane: return "Plane";
  }
  return "Fiducial";
}

MarkupsNode::Type MarkupsNode::typeFromName(const std::string& n) {
  if (n == "Fiducial" || n == "PointList") return Type::PointList;
  if (n == "Curve" || n == "OpenCurve") return Type::OpenCurve;
  if (n == "ClosedCurve") return Type::ClosedCurve;
  if (n == "Plane") return Type::Plane;
  throw std::invalid_argument("unsupported markups type '" + n + "'");
}

void MarkupsNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  DisplayableNode::copyFrom(other);
  if (auto* o = MarkupsNode::SafeDownCast(const_cast<Node*>(&other))) {
    type_ = o->type_;
    locked_ = o->locked_;
    labelFormat_ = o->labelFormat_;
    points_ = o->points_;
    labelCounter_ = o->labelCounter_;
    idCounter_ = o->idCounter_;
    Modified();
  }
}

vtkSmartPointer<DisplayNode> MarkupsNode::createDefaultDisplayNode() const {
  auto d = vtkSmartPointer<MarkupsDisplayNode>::New();
  d->setColor({1.0, 0.85, 0.2});
  return d;
}

void MarkupsNode::setType(Type t) {
  if (t == type_) return;
  type_ = t;
  Modified();
}

void MarkupsNode::setLocked(bool on) {
  if (on == locked_) return;
  locked_ = on;
  Modified();
}

void MarkupsNode::setLabelFormat(const std::string& f) {
  if (f == labelFormat_) return;
  labelFormat_ = f;
  Modified();
}

int MarkupsNode::maximumPoints() const { return type_ == Type::Plane ? 3 : 0; }

std::string MarkupsNode::nextLabel() {
  std::string out;
  ++labelCounter_;
  for (size_t i = 0; i < labelFormat_.size(); ++i) {
    if (labelFormat_[i] == '%' && i + 1 < labelFormat_.size()) {
      char c = labelFormat_[++i];
      if (c == 'N') out += name();
      else if (c == 'd') out += std::to_string(labelCounter_);
      else out += c;
    } else {
      out += labelFormat_[i];
    }
  }
  return out;
}

std::string MarkupsNode::nextPointID() {
  std::string id;
  auto taken = [this](const std::string& candidate) {
    for (auto& p : points_)
      if (p.id == candidate) return true;
    return false;
  };
  do {
    id = std::to_string(++idCounter_);
  } while (taken(id));
  return id;
}

int MarkupsNode::addPoint(const Vec3& lps, const std::string& label) {
  ControlPoint p;
  p.position = lps;
  p.label = label;
  return addControlPoint(p);
}

int MarkupsNode::addControlPoint(const ControlPoint& point) {
  if (locked_) return -1;
  if (maximumPoints() > 0 && pointCount() >= maximumPoints()) return -1;
  ControlPoint p = point;
  if (p.id.empty()) p.id = nextPointID();
  if (p.label.empty()) p.label = nextLabel();
  points_.push_back(p);
  Modified();
  return pointCount() - 1;
}

void MarkupsNode::setPointPosition(int i, const Vec3& lps) {
  ControlPoint& p = points_.at(i);
  if (p.position == lps && p.status == PositionStatus::Defined) return;
  p.position = lps;
  p.status = PositionStatus::Defined;
  Modified();
}

void MarkupsNode::setPointLabel(int i, const std::string& label) {
  if (points_.at(i).label == label) return;
  points_[i].label = label;
  Modified();
}

void MarkupsNode::setPointLocked(int i, bool locked) {
  if (points_.at(i).locked == locked) return;
  points_[i].locked = locked;
  Modified();
}

void MarkupsNode::setPointStatus(int i, PositionStatus s) {
  if (points_.at(i).status == s) return;
  points_[i].status = s;
  Modified();
}

void MarkupsNode::removePoint(int i) {
  if (i < 0 || i >= pointCount()) throw std::out_of_range("no control point " + std::to_string(i));
  points_.erase(points_.begin() + i);
  Modified();
}

void MarkupsNode::clearPoints() {
  if (points_.empty()) return;
  points_.clear();
  Modified();
}

int MarkupsNode::pointIndexByLabel(const std::string& label) const {
  for (int i = 0; i < pointCount(); ++i)
    if (points_[i].label == label) return i;
  return -1;
}

double MarkupsNode::curveLength() const {
  double len = 0;
  auto dist = [](const Vec3& a, const Vec3& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  };
  for (int i = 1; i < pointCount(); ++i) len += dist(points_[i - 1].position, points_[i].position);
  if (type_ == Type::ClosedCurve && pointCount() > 2) len += dist(points_.back().position, points_.front().position);
  return len;
}

void MarkupsNode::writeProperties(nlohmann::json& out) const {
  // Control points live in the .mrk.json file; here only what it lacks.
  DisplayableNode::writeProperties(out);
  out["markupsType"] = typeName(type_);
  out["labelCounter"] = labelCounter_;
}

void MarkupsNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  DisplayableNode::readProperties(in);
  if (in.contains("markupsType")) type_ = typeFromName(in["markupsType"].get<std::string>());
  labelCounter_ = in.value("labelCounter", labelCounter_);
  Modified();
}

} // namespace hepatica
