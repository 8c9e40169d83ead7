#include "ResectionLogic.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <vtkImageData.h>

#include "io/TextFile.h"
#include "mesh/LabelSurface.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"

namespace hepatica {

namespace attr = resection_attr;

namespace {

Color pathColour(const std::string& name) {
  if (name == "LHV") return {0.2, 0.5, 1.0};
  if (name == "MHV") return {0.1, 0.8, 0.9};
  if (name == "RHV") return {0.5, 0.3, 1.0};
  if (name == "LPV") return {1.0, 0.55, 0.1};
  return {1.0, 0.25, 0.2}; // RPV
}

PlanSource sourceOf(Scene* scene, const std::string& id, const std::string& what) {
  Node* node = id.empty() ? nullptr : scene->nodeByID(id);
  if (!node) throw std::invalid_argument(what + ": choose a model or a segmentation");
  PlanSource s{node->name(), nullptr, {}};
  if (auto* m = ModelNode::SafeDownCast(node)) {
    if (!m->polyData() || m->polyData()->GetNumberOfPolys() == 0)
      throw std::invalid_argument(what + " '" + node->name() + "': the model has no polygons");
    s.mesh = vtkSmartPointer<vtkPolyData>::New();
    s.mesh->DeepCopy(m->polyData());
    return s;
  }
  if (auto* seg = SegmentationNode::SafeDownCast(node)) {
    s.mask = maskFromSegmentation(*seg, 0, what + " '" + node->name() + "'");
    if (countNonZero(s.mask.mask) == 0)
      throw std::invalid_argument(what + " '" + node->name() + "': the segmentation is empty");
    return s;
  }
  throw std::invalid_argument(what + " '" + node->name() + "': neither a model nor a segmentation");
}

std::string anchorKey(const MarkupsNode& points) {
  std::string key = points.attribute(attr::Closed, "0");
  char buf[96];
  for (const ControlPoint& p : points.points()) {
    std::snprintf(buf, sizeof buf, ";%.4f,%.4f,%.4f", p.position[0], p.position[1], p.position[2]);
    key += buf;
  }
  return key;
}

void removeWhere(Scene* scene, const std::function<bool(Node*)>& match) {
  for (Node* n : scene->nodes())
    if (match(n)) scene->removeNodeAndDisplays(n);
}

void setCurvePoints(MarkupsNode& curve, const std::vector<Vec3>& points) {
  const bool locked = curve.locked();
  curve.setLocked(false);
  curve.clearPoints();
  for (const Vec3& p : points) {
    ControlPoint c;
    c.position = p;
    c.label = " ";
    c.visible = false; // the line is drawn, no glyph per point
    c.locked = true;
    curve.addControlPoint(c);
  }
  curve.setLocked(locked);
}

} // namespace

struct ResectionLogic::Surface {
  vtkMTimeType mtime = 0;
  TriMesh mesh;
  std::unique_ptr<SurfaceGraph> graph;
  std::unique_ptr<SurfaceLocator> locator;
};

vtkSmartPointer<vtkPolyData> liverSurfacePolyData(Node* liver) {
  if (auto* m = ModelNode::SafeDownCast(liver)) {
    if (!m->polyData() || m->polyData()->GetNumberOfPolys() == 0)
      throw std::invalid_argument(liver->name() + ": the model has no polygons");
    return m->polyData();
  }
  if (auto* seg = SegmentationNode::SafeDownCast(liver)) {
    const PlacedMask mask = maskFromSegmentation(*seg, 0, liver->name());
    LabelSurfaceOptions so;
    so.computeNormals = false;
    return surfaceFromMask(imageFromMask(mask.mask), mask.geometry, so);
  }
  throw std::invalid_argument(liver ? liver->name() + ": neither a model nor a segmentation" : "no liver chosen");
}

ResectionLogic::ResectionLogic(Scene* scene) : scene_(scene) {
  observer_ = std::make_unique<SceneObserver>(scene, [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
}

ResectionLogic::~ResectionLogic() = default;

// --- paths and segments -------------------------------------------------------

PlanInput ResectionLogic::gatherPlan(const PlanParameters& p) const {
  if (!(p.spacingMM > 0)) throw std::invalid_argument("grid spacing must be > 0 mm");
  if (!(p.pointSpacingMM > 0)) throw std::invalid_argument("path point spacing must be > 0 mm");
  PlanInput in;
  in.parameters = p;
  in.liver = sourceOf(scene_, p.liverID, "liver");
  in.portal = sourceOf(scene_, p.portalID, "portal veins");
  in.hepatic = sourceOf(scene_, p.hepaticID, "hepatic veins");
  if (!p.tumourID.empty()) sourceOf(scene_, p.tumourID, "tumours"); // refuse an unusable tumour now, not at resection
  in.liverName = in.liver.name;
  return in;
}

PlanResult ResectionLogic::computePlan(const PlanInput& in, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  progress.report(0.0, "voxelising the inputs");
  const HepatectomyInputs inputs = planInputs(in.liver, in.portal, in.hepatic, in.parameters.spacingMM);
  HepatectomyOptions options;
  options.segments.method = in.parameters.method;
  options.segments.umbilicalFissure = in.parameters.umbilicalFissure;
  options.pathPointSpacingMM = in.parameters.pointSpacingMM;
  Progress sub = progress.sub(0.1, 1.0);
  PlanResult r;
  r.plan = planHepatectomy(inputs, options, sub);
  r.report = planReport(r.plan);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.report["seconds"]["total"] = r.seconds;
  return r;
}

PlanNodes ResectionLogic::planNodesOf(const std::string& liverID) const {
  PlanNodes out;
  for (Node* n : scene_->nodes()) {
    if (n->attribute(attr::Liver) != liverID) continue;
    if (n->hasAttribute(attr::Path)) out.curveIDs.push_back(n->id());
    if (n->hasAttribute(attr::Segments)) out.segmentsID = n->id();
  }
  return out;
}

PlanNodes ResectionLogic::applyPlan(const PlanInput& in, const PlanResult& r) {
  const std::string liverID = in.parameters.liverID;
  UndoStep step(scene_, "Resection paths and segments");
  const PlanNodes old = planNodesOf(liverID);
  removeWhere(scene_, [&](Node* n) {
    return (n->attribute(attr::Liver) == liverID && (n->hasAttribute(attr::Path) || n->hasAttribute(attr::Segments))) ||
           (!old.segmentsID.empty() && n->attribute(attr::PartsOf) == old.segmentsID);
  });
  PlanNodes ids;
  for (const SurfaceCurve& c : r.plan.paths) {
    vtkSmartPointer<MarkupsNode> node = curveToMarkups(c);
    std::vector<Vec3> pts;
    for (const ControlPoint& p : node->points()) pts.push_back(p.position);
    setCurvePoints(*node, pts);
    node->setName(scene_->nodesByName(c.name).empty() ? c.name : scene_->uniqueName(c.name));
    node->setLocked(true); // derived from the vessels; recompute rather than edit
    node->setAttribute(attr::Liver, liverID);
    node->setAttribute(attr::Path, c.name);
    scene_->addNode(node);
    auto* d = MarkupsDisplayNode::SafeDownCast(node->ensureDisplayNode());
    d->setColor(pathColour(c.name));
    d->setLabelsVisible(false);
    ids.curveIDs.push_back(node->id());
  }
  vtkSmartPointer<SegmentationNode> seg = segmentsToNode(r.plan.segments);
  seg->setName(scene_->uniqueName(in.liverName + " functional segments"));
  seg->setAttribute(attr::Liver, liverID);
  seg->setAttribute(attr::Segments, toString(r.plan.segments.method));
  seg->setAttribute(attr::Tumour, in.parameters.tumourID);
  seg->setAttribute(attr::Report, r.report.dump());
  scene_->addNode(seg);
  seg->ensureDisplayNode();
  ids.segmentsID = seg->id();
  // The segments lie inside the liver's surface: make it see-through.
  if (auto* liver = ModelNode::SafeDownCast(scene_->nodeByID(liverID)))
    if (DisplayNode* d = liver->ensureDisplayNode(); d->opacity() > 0.35) {
      step.save(d);
      d->setOpacity(0.3);
    }
  return ids;
}

PlanNodes ResectionLogic::runPlan(const PlanParameters& p, PlanResult* result, Progress& progress) {
  const PlanInput in = gatherPlan(p);
  PlanResult r = computePlan(in, progress);
  const PlanNodes ids = applyPlan(in, r);
  if (result) *result = std::move(r);
  return ids;
}

// --- drawn curves and planes --------------------------------------------------

const ResectionLogic::Surface& ResectionLogic::surfaceOf(Node* liver) const {
  if (!liver) throw std::invalid_argument("the curve's liver is no longer in the scene");
  vtkMTimeType mtime = liver->GetMTime();
  if (auto* m = ModelNode::SafeDownCast(liver); m && m->polyData()) mtime = std::max(mtime, m->polyData()->GetMTime());
  auto& cached = surfaces_[liver->id()];
  if (cached && cached->mtime == mtime) return *cached;
  auto s = std::make_shared<Surface>();
  s->mtime = mtime;
  s->mesh = fromPolyData(liverSurfacePolyData(liver));
  s->graph = std::make_unique<SurfaceGraph>(s->mesh, 3);
  s->locator = std::make_unique<SurfaceLocator>(toPolyData(s->mesh));
  cached = s;
  return *cached;
}

DrawnCurveNodes ResectionLogic::newDrawnCurve(const std::string& liverID) {
  Node* liver = scene_->nodeByID(liverID);
  surfaceOf(liver); // refuses a liver without a surface before anything is added
  UndoStep step(scene_, "New resection curve");
  auto* curve = scene_->addNew<MarkupsNode>(scene_->uniqueName("Resection curve"));
  curve->setType(MarkupsNode::Type::OpenCurve);
  curve->setLocked(true); // follows its control points
  curve->setAttribute(attr::Liver, liverID);
  auto* cd = MarkupsDisplayNode::SafeDownCast(curve->ensureDisplayNode());
  cd->setColor({1.0, 0.85, 0.1});
  cd->setLabelsVisible(false);
  auto* points = scene_->addNew<MarkupsNode>(curve->name() + " points");
  points->setType(MarkupsNode::Type::PointList);
  points->setLabelFormat("%d");
  points->setAttribute(attr::Liver, liverID);
  points->setAttribute(attr::DrawnCurve, curve->id());
  auto* pd = MarkupsDisplayNode::SafeDownCast(points->ensureDisplayNode());
  pd->setColor({1.0, 0.85, 0.1});
  pd->setGlyphSize(3.0);
  curve->setAttribute(attr::TracedFrom, anchorKey(*points));
  return {points->id(), curve->id()};
}

MarkupsNode* ResectionLogic::drawnPoints(Node* node) const {
  auto* m = MarkupsNode::SafeDownCast(node);
  if (!m) return nullptr;
  if (m->hasAttribute(attr::DrawnCurve)) return m;
  for (auto* p : scene_->nodesOfType<MarkupsNode>())
    if (p->attribute(attr::DrawnCurve) == m->id()) return p;
  return nullptr;
}

MarkupsNode* ResectionLogic::drawnCurve(Node* node) const {
  MarkupsNode* points = drawnPoints(node);
  return points ? MarkupsNode::SafeDownCast(scene_->nodeByID(points->attribute(attr::DrawnCurve))) : nullptr;
}

std::vector<std::string> ResectionLogic::retrace(MarkupsNode* points) {
  MarkupsNode* curve = drawnCurve(points);
  if (!curve || retracing_) return {};
  const Surface& surface = surfaceOf(scene_->nodeByID(points->attribute(attr::Liver)));
  std::vector<Vec3> anchors;
  for (const ControlPoint& p : points->points()) anchors.push_back(p.position);
  const DrawnCurve traced =
      traceDrawnCurve(*surface.graph, *surface.locator, anchors, points->attribute(attr::Closed) == "1", snapTolerance_);
  retracing_ = true;
  {
    UndoStep step(scene_, "Trace resection curve");
    step.save(points);
    step.save(curve);
    ModifyScope batchPoints(points), batchCurve(curve);
    for (size_t i = 0; i < anchors.size(); ++i)
      if (traced.snapDistance[i] > 1e-9) points->setPointPosition(int(i), traced.anchors[i]);
    setCurvePoints(*curve, traced.path);
    curve->setType(traced.closed ? MarkupsNode::Type::ClosedCurve : MarkupsNode::Type::OpenCurve);
    curve->setAttribute(attr::TracedFrom, anchorKey(*points));
  }
  retracing_ = false;
  return traced.warnings;
}

std::vector<std::string> ResectionLogic::editDrawn(MarkupsNode* points, const char* what, const std::function<void()>& edit) {
  UndoStep step(scene_, what);
  step.save(points);
  retracing_ = true; // one trace for the whole edit
  try {
    edit();
  } catch (...) {
    retracing_ = false;
    throw;
  }
  retracing_ = false;
  return retrace(points);
}

std::vector<std::string> ResectionLogic::addDrawnPoint(MarkupsNode* points, const Vec3& lps) {
  if (!drawnCurve(points)) throw std::invalid_argument("not the control points of a drawn resection curve");
  return editDrawn(points, "Add curve point", [&] { points->addPoint(lps); });
}

std::vector<std::string> ResectionLogic::moveDrawnPoint(MarkupsNode* points, int index, const Vec3& lps) {
  if (!drawnCurve(points) || index < 0 || index >= points->pointCount()) return {};
  return editDrawn(points, "Move curve point", [&] { points->setPointPosition(index, lps); });
}

std::vector<std::string> ResectionLogic::removeDrawnPoint(MarkupsNode* points, int index) {
  if (!drawnCurve(points) || index < 0 || index >= points->pointCount()) return {};
  return editDrawn(points, "Delete curve point", [&] { points->removePoint(index); });
}

std::vector<std::string> ResectionLogic::setDrawnClosed(MarkupsNode* points, bool closed) {
  if (!drawnCurve(points)) return {};
  return editDrawn(points, closed ? "Close curve" : "Open curve",
                   [&] { points->setAttribute(attr::Closed, closed ? "1" : "0"); });
}

void ResectionLogic::onSceneEvent(unsigned long event, Node* node) {
  if (event != Scene::NodeModifiedEvent || retracing_ || !node || !node->hasAttribute(attr::DrawnCurve)) return;
  auto* points = MarkupsNode::SafeDownCast(node);
  MarkupsNode* curve = drawnCurve(points);
  if (!curve || curve->attribute(attr::TracedFrom) == anchorKey(*points)) return;
  try {
    lastWarnings_ = retrace(points);
  } catch (const std::exception& e) {
    retracing_ = false;
    lastWarnings_ = {e.what()};
  }
}

std::string ResectionLogic::newResectionPlane(const std::string& liverID) {
  Node* liver = scene_->nodeByID(liverID);
  const Surface& s = surfaceOf(liver);
  Vec3 c{0, 0, 0};
  for (int v = 0; v < s.mesh.vertexCount(); ++v)
    for (int a = 0; a < 3; ++a) c[a] += s.mesh.V(v, a) / s.mesh.vertexCount();
  UndoStep step(scene_, "New resection plane");
  auto* plane = scene_->addNew<MarkupsNode>(scene_->uniqueName("Resection plane"));
  plane->setType(MarkupsNode::Type::Plane);
  plane->setLabelFormat("%N-%d");
  // Through the centre, spanned by the posterior and superior axes: normal along x (left-right).
  plane->addPoint(c);
  plane->addPoint({c[0], c[1] + 30, c[2]});
  plane->addPoint({c[0], c[1], c[2] + 30});
  plane->setAttribute(attr::Plane, liverID);
  MarkupsDisplayNode::SafeDownCast(plane->ensureDisplayNode())->setColor({0.3, 0.9, 0.4});
  return plane->id();
}

// --- virtual resection --------------------------------------------------------

namespace {

Plane planeOf(const MarkupsNode& m) {
  if (m.type() != MarkupsNode::Type::Plane || m.pointCount() < 3)
    throw std::invalid_argument("resection plane '" + m.name() + "': needs three control points");
  const Vec3 &a = m.point(0).position, &b = m.point(1).position, &c = m.point(2).position;
  const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  Vec3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len < 1e-9) throw std::invalid_argument("resection plane '" + m.name() + "': its three points lie on a line");
  for (double& x : n) x /= len;
  return {a, n};
}

} // namespace

ResectionInput ResectionLogic::gatherResection(const ResectionParameters& p) const {
  auto* seg = SegmentationNode::SafeDownCast(p.segmentsID.empty() ? nullptr : scene_->nodeByID(p.segmentsID));
  if (!seg || !seg->hasAttribute(attr::Segments))
    throw std::invalid_argument("compute the functional segments first (no segments chosen)");
  ResectionInput in;
  in.parameters = p;
  in.segments = maskFromSegmentation(*seg, 0, seg->name());
  // Labels 1-8 rather than the union: read each segment's mask.
  std::fill(in.segments.mask.data.begin(), in.segments.mask.data.end(), 0);
  for (const Segment& s : seg->segments()) {
    int k = 0;
    for (int i = 1; i <= 8; ++i)
      if (s.name == segmentName(i)) k = i;
    if (!k) continue;
    auto m = seg->segmentMask(s.id);
    const auto* v = static_cast<const uint8_t*>(m->GetScalarPointer());
    for (size_t i = 0; i < in.segments.mask.size(); ++i)
      if (v[i]) in.segments.mask.data[i] = uint8_t(k);
  }
  in.liver = in.segments;
  for (auto& v : in.liver.mask.data) v = v ? 1 : 0;
  if (countNonZero(in.liver.mask) == 0) throw std::invalid_argument(seg->name() + ": the segments are empty");
  const std::string tumourID = seg->attribute(attr::Tumour);
  if (!tumourID.empty()) {
    if (!scene_->nodeByID(tumourID))
      throw std::invalid_argument("the tumours the segments were computed with are no longer in the scene");
    in.tumour = onPlanGrid(sourceOf(scene_, tumourID, "tumours"), in.liver);
  }
  Node* liver = scene_->nodeByID(seg->attribute(attr::Liver));
  in.surface = vtkSmartPointer<vtkPolyData>::New();
  if (liver) in.surface->DeepCopy(liverSurfacePolyData(liver));
  in.choice.by = p.by == ResectBy::Segments ? "segments" : p.by == ResectBy::Plane ? "plane" : "curves";
  if (p.by == ResectBy::Segments) {
    if (p.removedSegments.empty()) throw std::invalid_argument("choose the segments to remove");
    in.choice.removedSegments = p.removedSegments;
  } else if (p.by == ResectBy::Plane) {
    auto* plane = MarkupsNode::SafeDownCast(p.planeID.empty() ? nullptr : scene_->nodeByID(p.planeID));
    if (!plane) throw std::invalid_argument("choose a resection plane (or create one)");
    in.plane = planeOf(*plane);
    in.choice.sources = {plane->name()};
  } else {
    if (p.curveIDs.empty()) throw std::invalid_argument("choose the curves the resection follows");
    for (const std::string& id : p.curveIDs) {
      auto* c = MarkupsNode::SafeDownCast(scene_->nodeByID(id));
      if (!c || c->pointCount() == 0) throw std::invalid_argument("a chosen curve is missing or has no points");
      in.choice.sources.push_back(c->name());
      for (const ControlPoint& q : c->points()) in.curvePoints.push_back(q.position);
    }
  }
  in.planReport = nlohmann::json::parse(seg->attribute(attr::Report, "{}"), nullptr, false);
  if (in.planReport.is_discarded()) in.planReport = nlohmann::json::object();
  return in;
}

ResectionResult ResectionLogic::computeResection(const ResectionInput& in, Progress& progress) {
  progress.report(0.0, "virtual resection");
  ResectionResult r;
  const Mask* tumour = in.tumour.size() ? &in.tumour : nullptr;
  const ResectionParameters& p = in.parameters;
  if (p.by == ResectBy::Segments) {
    r.resection = resectSegments(in.liver, in.segments, p.removedSegments, tumour);
  } else {
    const ResectionSurface surface = p.by == ResectBy::Plane ? ResectionSurface::fromPlane(in.plane)
                                                             : ResectionSurface::fromPoints(in.curvePoints);
    const std::string what = p.by == ResectBy::Plane ? "the plane '" + in.choice.sources.front() + "'" : "the curves";
    try {
      r.resection = resectBySurface(in.liver, surface, p.side, tumour);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + ": " + e.what());
    }
  }
  progress.report(0.6, "volumes per segment and part surfaces");
  r.split = splitBySegment(r.resection, in.segments);
  if (in.surface && in.surface->GetNumberOfPolys() > 0) r.surfaces = partSurfaces(fromPolyData(in.surface), r.resection);
  r.report = in.planReport;
  r.report["virtual_resection"] = virtualResectionReport(r.resection, in.choice, &in.segments);
  progress.report(1.0);
  return r;
}

ResectionNodes ResectionLogic::applyResection(const ResectionInput& in, const ResectionResult& r) {
  const std::string segID = in.parameters.segmentsID;
  Node* segments = scene_->nodeByID(segID);
  UndoStep step(scene_, "Virtual resection");
  removeWhere(scene_, [&](Node* n) { return n->attribute(attr::PartsOf) == segID; });
  const std::string base = segments ? segments->attribute(attr::Liver) : std::string();
  const std::string liverName = scene_->nodeByID(base) ? scene_->nodeByID(base)->name() : std::string("Liver");
  ResectionNodes ids;
  auto parts = vtkSmartPointer<SegmentationNode>::New();
  parts->setName(scene_->uniqueName(liverName + " resection"));
  std::vector<Segment> list(2);
  list[0].id = "Remnant", list[0].name = "Remnant", list[0].color = {0.35, 0.8, 0.35}, list[0].labelValue = 1;
  list[1].id = "Resected", list[1].name = "Resected", list[1].color = {0.9, 0.25, 0.25}, list[1].labelValue = 2;
  parts->setContent({imageFromMask(r.resection.parts.mask)}, list, r.resection.parts.geometry);
  parts->setAttribute(attr::PartsOf, segID);
  parts->setAttribute(attr::Report, r.report.dump());
  scene_->addNode(parts);
  parts->ensureDisplayNode();
  ids.partsID = parts->id();
  const char* names[2] = {" remnant surface", " resected surface"};
  const Color colours[2] = {{0.35, 0.8, 0.35}, {0.9, 0.25, 0.25}};
  for (int k = 0; k < 2; ++k) {
    if (!r.surfaces[size_t(k)]) continue;
    auto* m = scene_->addNew<ModelNode>(scene_->uniqueName(liverName + names[k]));
    m->setPolyData(r.surfaces[size_t(k)]);
    m->setAttribute(attr::PartsOf, segID);
    m->ensureDisplayNode()->setColor(colours[k]);
    (k == 0 ? ids.remnantModelID : ids.resectedModelID) = m->id();
  }
  // The parts replace the segments in the views.
  if (auto* d = segments ? DisplayableNode::SafeDownCast(segments)->displayNode() : nullptr; d && d->visible()) {
    step.save(d);
    d->setVisible(false);
  }
  return ids;
}

ResectionNodes ResectionLogic::runResection(const ResectionParameters& p, ResectionResult* result) {
  const ResectionInput in = gatherResection(p);
  ResectionResult r = computeResection(in);
  const ResectionNodes ids = applyResection(in, r);
  if (result) *result = std::move(r);
  return ids;
}

std::vector<VolumeRow> ResectionLogic::volumeRows(const ResectionResult& r) {
  std::vector<VolumeRow> rows;
  for (int s = 1; s <= 8; ++s)
    rows.push_back({std::string("Segment ") + segmentName(s), r.split.resectedML[size_t(s)] + r.split.remnantML[size_t(s)],
                    r.split.resectedML[size_t(s)], r.split.remnantML[size_t(s)]});
  const ResectionVolumes& v = r.resection.volumes;
  rows.push_back({"Liver", v.liverML, v.resectedML, v.remnantML});
  rows.push_back({"Tumour (excluded)", v.tumourML, v.tumourML - (v.remnantML - v.flrvML), v.remnantML - v.flrvML});
  rows.push_back({"Functional liver", v.liverML - v.tumourML, v.resectedML - (v.tumourML - (v.remnantML - v.flrvML)),
                  v.flrvML});
  return rows;
}

nlohmann::json ResectionLogic::report(const std::string& segmentsID) const {
  Node* seg = scene_->nodeByID(segmentsID);
  if (!seg || !seg->hasAttribute(attr::Segments)) throw std::invalid_argument("compute the functional segments first");
  std::string text = seg->attribute(attr::Report, "{}");
  for (Node* n : scene_->nodes())
    if (SegmentationNode::SafeDownCast(n) && n->attribute(attr::PartsOf) == segmentsID) text = n->attribute(attr::Report, text);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument(seg->name() + ": the stored report is not valid JSON");
  return j;
}

void ResectionLogic::saveReport(const std::string& segmentsID, const std::string& path) const {
  io::writeTextFile(path, report(segmentsID).dump(2) + "\n");
}

} // namespace hepatica
