#include "landmarks/SurfaceLandmarks.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>
#include <vtkPolyData.h>

#include "scene/MarkupsNode.h"

namespace hepatica {

using nlohmann::json;

std::string toString(LandmarkState s) {
  switch (s) {
  case LandmarkState::Unplaced: return "unplaced";
  case LandmarkState::Proposed: return "proposed";
  case LandmarkState::Placed: return "placed";
  case LandmarkState::Skipped: return "skipped";
  }
  return "unplaced";
}

namespace {

json attributeJson(const MarkupsNode& node, const char* key, json fallback) {
  if (!node.hasAttribute(key)) return fallback;
  json j = json::parse(node.attribute(key), nullptr, false);
  return j.type() == fallback.type() ? j : fallback;
}

std::set<std::string> skippedSet(const MarkupsNode& node) {
  std::set<std::string> out;
  for (const json& l : attributeJson(node, kSkippedAttribute, json::array()))
    if (l.is_string()) out.insert(l.get<std::string>());
  return out;
}

} // namespace

int applyTemplate(MarkupsNode& node, const LandmarkTemplate& t) {
  ModifyScope batch(&node);
  int added = 0;
  for (const auto& d : t.landmarks) {
    if (node.pointIndexByLabel(d.label) >= 0) continue;
    ControlPoint p;
    p.label = d.label;
    p.description = d.name;
    p.status = PositionStatus::Undefined;
    if (node.addControlPoint(p) >= 0) ++added;
  }
  node.setAttribute(kTemplateAttribute, t.id);
  return added;
}

LandmarkState landmarkState(const MarkupsNode& node, int index) {
  const ControlPoint& p = node.point(index);
  if (p.status == PositionStatus::Defined) return LandmarkState::Placed;
  if (isSkipped(node, p.label)) return LandmarkState::Skipped;
  return p.status == PositionStatus::Preview ? LandmarkState::Proposed : LandmarkState::Unplaced;
}

int nextUnplaced(const MarkupsNode& node) {
  for (int i = 0; i < node.pointCount(); ++i) {
    const LandmarkState s = landmarkState(node, i);
    if (s == LandmarkState::Unplaced || s == LandmarkState::Proposed) return i;
  }
  return -1;
}

bool isSkipped(const MarkupsNode& node, const std::string& label) { return skippedSet(node).count(label) > 0; }

void setSkipped(MarkupsNode& node, const std::string& label, bool skipped) {
  std::set<std::string> s = skippedSet(node);
  if (skipped ? !s.insert(label).second : s.erase(label) == 0) return;
  if (s.empty()) node.removeAttribute(kSkippedAttribute);
  else node.setAttribute(kSkippedAttribute, json(std::vector<std::string>(s.begin(), s.end())).dump());
}

std::optional<SurfacePoint> surfaceBinding(const MarkupsNode& node, int index) {
  const json all = attributeJson(node, kSurfaceAttribute, json::object());
  const std::string& id = node.point(index).id;
  if (!all.contains(id)) return std::nullopt;
  const json& b = all[id];
  if (!b.is_object() || !b.contains("cell") || !b["cell"].is_number_integer() || !b.contains("bary") ||
      !b["bary"].is_array() || b["bary"].size() != 3)
    return std::nullopt;
  SurfacePoint s;
  s.cell = b["cell"].get<long long>();
  for (int k = 0; k < 3; ++k) s.bary[k] = b["bary"][k].get<double>();
  s.position = node.point(index).position;
  return s;
}

void setSurfaceBinding(MarkupsNode& node, int index, const SurfacePoint& s) {
  json all = attributeJson(node, kSurfaceAttribute, json::object());
  all[node.point(index).id] = {{"cell", s.cell}, {"bary", s.bary}};
  node.setAttribute(kSurfaceAttribute, all.dump());
}

void clearSurfaceBinding(MarkupsNode& node, int index) {
  json all = attributeJson(node, kSurfaceAttribute, json::object());
  if (!all.erase(node.point(index).id)) return;
  if (all.empty()) node.removeAttribute(kSurfaceAttribute);
  else node.setAttribute(kSurfaceAttribute, all.dump());
}

void pruneSurfaceBindings(MarkupsNode& node) {
  json all = attributeJson(node, kSurfaceAttribute, json::object()), kept = json::object();
  for (const auto& p : node.points())
    if (all.contains(p.id)) kept[p.id] = all[p.id];
  if (kept.size() == all.size()) return;
  if (kept.empty()) node.removeAttribute(kSurfaceAttribute);
  else node.setAttribute(kSurfaceAttribute, kept.dump());
}

SurfacePoint placeOnSurface(MarkupsNode& node, int index, const SurfaceLocator& surface, const Vec3& lps,
                            bool proposed) {
  const SurfacePoint s = surface.closest(lps);
  ModifyScope batch(&node);
  node.setPointPosition(index, s.position);
  if (proposed) node.setPointStatus(index, PositionStatus::Preview);
  setSkipped(node, node.point(index).label, false);
  setSurfaceBinding(node, index, s);
  return s;
}

double bindingResidual(const MarkupsNode& node, vtkPolyData* surface) {
  double worst = 0;
  for (int i = 0; i < node.pointCount(); ++i) {
    const auto b = surfaceBinding(node, i);
    if (!b) continue;
    const Vec3 q = surfacePosition(surface, b->cell, b->bary), &p = node.point(i).position;
    worst = std::max(worst, std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                      (p[2] - q[2]) * (p[2] - q[2])));
  }
  return worst;
}

} // namespace hepatica
