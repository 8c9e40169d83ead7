#include "ResectionLogic.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <vtkImageData.h>

#include <vtkDataArray.h>
#include <vtkPointData.h>

#include "io/TextFile.h"
#include "resection/BendableResectionSurface.h"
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

bool hasLabelledVoxel(const SegmentationNode& seg) {
  for (int i = 0; i < seg.layerCount(); ++i)
    if (vtkDataArray* a = seg.layer(i) ? seg.layer(i)->GetPointData()->GetScalars() : nullptr; a && a->GetRange()[1] > 0)
      return true;
  return false;
}

/// The node of an input, refused as sourceOf would refuse it, without copying its data.
Node* usableSource(Scene* scene, const std::string& id, const std::string& what) {
  Node* node = id.empty() ? nullptr : scene->nodeByID(id);
  if (!node) throw std::invalid_argument(what + ": choose a model or a segmentation");
  if (auto* m = ModelNode::SafeDownCast(node)) {
    if (!m->polyData() || m->polyData()->GetNumberOfPolys() == 0)
      throw std::invalid_argument(what + " '" + node->name() + "': the model has no polygons");
    return node;
  }
  if (auto* seg = SegmentationNode::SafeDownCast(node)) {
    if (!hasLabelledVoxel(*seg)) throw std::invalid_argument(what + " '" + node->name() + "': the segmentation is empty");
    return node;
  }
  throw std::invalid_argument(what + " '" + node->name() + "': neither a model nor a segmentation");
}

PlanSource sourceOf(Scene* scene, const std::string& id, const std::string& what) {
  Node* node = usableSource(scene, id, what);
  PlanSource s{node->name(), nullptr, {}};
  if (auto* m = ModelNode::SafeDownCast(node)) {
    s.mesh = vtkSmartPointer<vtkPolyData>::New();
    s.mesh->DeepCopy(m->polyData());
  } else {
    s.mask = maskFromSegmentation(*SegmentationNode::SafeDownCast(node), 0, what + " '" + node->name() + "'");
  }
  return s;
}

std::string anchorKey(const MarkupsNode& points) {
  std::string key = points.attribute(attr::Closed, "0") + points.attribute(attr::SurfaceNormal);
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
  Bounds bounds{};
  std::unique_ptr<SurfaceGraph> graph;     // built by tracingOf
  std::unique_ptr<SurfaceLocator> locator; // built by tracingOf
};

struct ResectionLogic::HandleFit {
  std::vector<Vec3> handles;
  std::string normal;
  ResectionSurface surface;
};

namespace {

vtkSmartPointer<vtkPolyData> surfaceOfMask(const PlacedMask& mask) {
  LabelSurfaceOptions so;
  so.computeNormals = false;
  return surfaceFromMask(imageFromMask(mask.mask), mask.geometry, so);
}

} // namespace

vtkSmartPointer<vtkPolyData> liverSurfacePolyData(Node* liver) {
  if (auto* m = ModelNode::SafeDownCast(liver)) {
    if (!m->polyData() || m->polyData()->GetNumberOfPolys() == 0)
      throw std::invalid_argument(liver->name() + ": the model has no polygons");
    return m->polyData();
  }
  if (auto* seg = SegmentationNode::SafeDownCast(liver)) return surfaceOfMask(maskFromSegmentation(*seg, 0, liver->name()));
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
  if (!p.tumourID.empty()) usableSource(scene_, p.tumourID, "tumours"); // refuse an unusable tumour now, not at resection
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

// --- drawn curves and planes --------------------------------------------------

namespace {

vtkMTimeType surfaceTime(Node* liver) {
  vtkMTimeType mtime = liver->GetMTime();
  if (auto* m = ModelNode::SafeDownCast(liver); m && m->polyData()) mtime = std::max(mtime, m->polyData()->GetMTime());
  return mtime;
}

} // namespace

const ResectionLogic::Surface& ResectionLogic::surfaceOf(Node* liver) const {
  if (!liver) throw std::invalid_argument("choose the liver (none is chosen, or it is no longer in the scene)");
  const vtkMTimeType mtime = surfaceTime(liver);
  auto& cached = surfaces_[liver->id()];
  if (cached && cached->mtime == mtime) return *cached;
  auto s = std::make_shared<Surface>();
  s->mtime = mtime;
  s->mesh = fromPolyData(liverSurfacePolyData(liver));
  for (int a = 0; a < 3; ++a) {
    s->bounds[size_t(2 * a)] = s->mesh.vertexCount() ? s->mesh.V.col(a).minCoeff() : 0.0;
    s->bounds[size_t(2 * a + 1)] = s->mesh.vertexCount() ? s->mesh.V.col(a).maxCoeff() : 0.0;
  }
  cached = s;
  return *cached;
}

const ResectionLogic::Surface& ResectionLogic::tracingOf(Node* liver) const {
  surfaceOf(liver);
  Surface& s = *surfaces_.at(liver->id());
  if (!s.graph) s.graph = std::make_unique<SurfaceGraph>(s.mesh, 3);
  if (!s.locator) s.locator = std::make_unique<SurfaceLocator>(toPolyData(s.mesh));
  return s;
}

size_t ResectionLogic::cachedTracingCount() const {
  size_t n = 0;
  for (const auto& [id, s] : surfaces_) n += s && s->graph && s->locator;
  return n;
}

DrawnCurveNodes ResectionLogic::newDrawnCurve(const std::string& liverID) {
  Node* liver = scene_->nodeByID(liverID);
  tracingOf(liver); // refuses a liver without a surface before anything is added; ready for the first point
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
  const Surface& surface = tracingOf(scene_->nodeByID(points->attribute(attr::Liver)));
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
  if (event == Scene::NodeRemovedEvent && node) surfaces_.erase(node->id()), handleFits_.erase(node->id());
  if (event == Scene::NodeModifiedEvent && !retracing_ && node && node->hasAttribute(attr::SurfaceModel)) {
    try {
      lastWarnings_.clear();
      rebuildSurface(MarkupsNode::SafeDownCast(node));
    } catch (const std::exception& e) {
      lastWarnings_ = {e.what()};
    }
    return;
  }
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

namespace {

Vec3 centreOf(const TriMesh& mesh) {
  Vec3 c{0, 0, 0};
  for (int v = 0; v < mesh.vertexCount(); ++v)
    for (int a = 0; a < 3; ++a) c[a] += mesh.V(v, a) / mesh.vertexCount();
  return c;
}

/// The plane's three control points: `point`, then 30 mm along two in-plane
/// axes ordered so that their cross product is `normal`.
void setPlanePoints(MarkupsNode& plane, const Vec3& point, const Vec3& normal) {
  const ResectionSurface frame = ResectionSurface::fromPlane({point, normal});
  const Vec3 &u = frame.u(), &v = frame.v();
  const std::array<Vec3, 3> p{point, Vec3{point[0] + 30 * u[0], point[1] + 30 * u[1], point[2] + 30 * u[2]},
                              Vec3{point[0] + 30 * v[0], point[1] + 30 * v[1], point[2] + 30 * v[2]}};
  ModifyScope batch(&plane);
  while (plane.pointCount() > 3) plane.removePoint(plane.pointCount() - 1);
  for (int i = 0; i < 3; ++i) {
    if (i < plane.pointCount()) plane.setPointPosition(i, p[size_t(i)]);
    else plane.addPoint(p[size_t(i)]);
  }
}

Vec3 parseVec3(const std::string& text) {
  Vec3 v{1, 0, 0};
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf", &v[0], &v[1], &v[2]) != 3) return {1, 0, 0};
  return v;
}

std::string formatVec3(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g", v[0], v[1], v[2]);
  return buf;
}

std::vector<Vec3> positionsOf(const MarkupsNode& m) {
  std::vector<Vec3> out;
  for (const ControlPoint& p : m.points()) out.push_back(p.position);
  return out;
}

} // namespace

std::string ResectionLogic::newResectionPlane(const std::string& liverID) {
  Node* liver = scene_->nodeByID(liverID);
  const Surface& s = surfaceOf(liver);
  UndoStep step(scene_, "New resection plane");
  auto* plane = scene_->addNew<MarkupsNode>(scene_->uniqueName("Resection plane"));
  plane->setType(MarkupsNode::Type::Plane);
  plane->setLabelFormat("%N-%d");
  // Through the centre, spanned by the posterior and superior axes: normal along x (left-right).
  setPlanePoints(*plane, centreOf(s.mesh), {1, 0, 0});
  plane->setAttribute(attr::Plane, liverID);
  MarkupsDisplayNode::SafeDownCast(plane->ensureDisplayNode())->setColor({0.3, 0.9, 0.4});
  return plane->id();
}

std::string ResectionLogic::placeResectionPlane(const std::string& liverID, const std::string& planeID, const Vec3& point,
                                                Vec3 normal) {
  const double len = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  if (!(len > 1e-12)) throw std::invalid_argument("resection plane: the view gave no direction for the normal");
  for (double& x : normal) x /= len;
  UndoStep step(scene_, "Place resection plane");
  auto* plane = MarkupsNode::SafeDownCast(planeID.empty() ? nullptr : scene_->nodeByID(planeID));
  if (!plane || plane->type() != MarkupsNode::Type::Plane) plane = MarkupsNode::SafeDownCast(scene_->nodeByID(newResectionPlane(liverID)));
  step.save(plane);
  setPlanePoints(*plane, point, normal);
  return plane->id();
}

// --- bendable resection surface -------------------------------------------------

SurfaceNodes ResectionLogic::newResectionSurface(const std::string& liverID, const std::string& planeID, int n) {
  Node* liver = scene_->nodeByID(liverID);
  const Surface& s = surfaceOf(liver);
  Plane plane{centreOf(s.mesh), {1, 0, 0}};
  if (!planeID.empty()) {
    auto* p = MarkupsNode::SafeDownCast(scene_->nodeByID(planeID));
    if (!p) throw std::invalid_argument("the resection plane is no longer in the scene");
    plane = planeOf(*p);
  }
  const std::vector<Vec3> handles = handleGridOnPlane(plane, s.mesh, n);
  UndoStep step(scene_, "New resection surface");
  auto* model = scene_->addNew<ModelNode>(scene_->uniqueName("Resection surface"));
  model->setAttribute(attr::Liver, liverID);
  DisplayNode* md = model->ensureDisplayNode();
  md->setColor({0.95, 0.75, 0.2});
  md->setOpacity(0.6);
  auto* points = scene_->addNew<MarkupsNode>(model->name() + " handles");
  points->setType(MarkupsNode::Type::PointList);
  points->setLabelFormat("%d");
  points->setAttribute(attr::Liver, liverID);
  points->setAttribute(attr::SurfaceNormal, formatVec3(plane.normal));
  {
    ModifyScope batch(points);
    for (const Vec3& h : handles) points->addPoint(h);
  }
  auto* pd = MarkupsDisplayNode::SafeDownCast(points->ensureDisplayNode());
  pd->setColor({0.95, 0.75, 0.2});
  pd->setGlyphSize(3.0);
  points->setAttribute(attr::SurfaceModel, model->id()); // last: from now on the observer keeps the model up to date
  rebuildSurface(points);
  return {points->id(), model->id()};
}

MarkupsNode* ResectionLogic::surfaceHandles(Node* node) const {
  if (!node) return nullptr;
  if (node->hasAttribute(attr::SurfaceModel)) return MarkupsNode::SafeDownCast(node);
  for (auto* p : scene_->nodesOfType<MarkupsNode>())
    if (p->attribute(attr::SurfaceModel) == node->id()) return p;
  return nullptr;
}

void ResectionLogic::rebuildSurface(MarkupsNode* handles) {
  auto* model = handles ? ModelNode::SafeDownCast(scene_->nodeByID(handles->attribute(attr::SurfaceModel))) : nullptr;
  if (!model) return;
  const std::string key = anchorKey(*handles);
  if (model->attribute(attr::BuiltFrom) == key && model->polyData()) return;
  const Surface& s = surfaceOf(scene_->nodeByID(handles->attribute(attr::Liver)));
  vtkSmartPointer<vtkPolyData> mesh = resectionSurfaceMesh(handleSurface(*handles), s.bounds);
  UndoStep step(scene_, "Bend resection surface");
  step.save(model);
  ModifyScope batch(model);
  model->setPolyData(mesh);
  model->setAttribute(attr::BuiltFrom, key);
}

bool ResectionLogic::holdHandleOnOwnSurface(MarkupsNode* node, int index, const Vec3& world, const std::string& view) const {
  if (!node || !node->hasAttribute(attr::SurfaceModel) || index < 0 || index >= node->pointCount()) return false;
  if (view == "axial" || view == "sagittal" || view == "coronal") return false; // slice views: on the slice plane
  try {
    return std::abs(handleSurface(*node).height(world)) < 0.5;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

const ResectionSurface& ResectionLogic::handleSurface(const MarkupsNode& handles) const {
  const std::vector<Vec3> positions = positionsOf(handles);
  const std::string normal = handles.attribute(attr::SurfaceNormal);
  auto& fit = handleFits_[handles.id()];
  if (!fit || fit->handles != positions || fit->normal != normal)
    fit = std::make_shared<HandleFit>(
        HandleFit{positions, normal, ResectionSurface::throughPoints(positions, parseVec3(normal))});
  return fit->surface;
}

// --- curves from elsewhere ------------------------------------------------------

std::vector<std::string> ResectionLogic::curveSnap(const MarkupsNode& curve, const std::string& liverID,
                                                   const std::string& action, std::vector<Vec3>* snapped) const {
  const Surface& s = tracingOf(scene_->nodeByID(liverID));
  SnappedPoints r = snapPointsToSurface(*s.locator, positionsOf(curve), snapTolerance_, "curve '" + curve.name() + "': point",
                                        action);
  if (snapped) *snapped = std::move(r.positions);
  return r.warnings;
}

std::vector<std::string> ResectionLogic::checkCurveOnSurface(const MarkupsNode& curve, const std::string& liverID) const {
  return curveSnap(curve, liverID, "snap the curve onto the liver (Snap) before resecting along it", nullptr);
}

std::vector<std::string> ResectionLogic::snapCurve(MarkupsNode* curve, const std::string& liverID) {
  if (!curve || curve->pointCount() == 0) throw std::invalid_argument("choose a curve with points to snap");
  std::vector<Vec3> snapped;
  const std::vector<std::string> warnings = curveSnap(*curve, liverID, "snapped onto it", &snapped);
  if (drawnCurve(curve)) return warnings; // a drawn curve is on the surface by construction
  UndoStep step(scene_, "Snap curve onto the liver");
  step.save(curve);
  const bool locked = curve->locked();
  ModifyScope batch(curve);
  curve->setLocked(false);
  for (size_t i = 0; i < snapped.size(); ++i) curve->setPointPosition(int(i), snapped[i]);
  curve->setLocked(locked);
  return warnings;
}

// --- virtual resection --------------------------------------------------------



ResectionInput ResectionLogic::gatherResection(const ResectionParameters& p) const {
  auto* seg = SegmentationNode::SafeDownCast(p.segmentsID.empty() ? nullptr : scene_->nodeByID(p.segmentsID));
  if (!seg || !seg->hasAttribute(attr::Segments))
    throw std::invalid_argument("compute the functional segments first (no segments chosen)");
  ResectionInput in;
  in.parameters = p;
  // Labels 1-8 from each segment's mask; the liver is their union.
  if (!seg->hasGrid()) throw std::invalid_argument(seg->name() + ": segmentation has no voxel grid");
  int dims[3];
  seg->dimensions(dims);
  in.segments.geometry = seg->geometry();
  in.segments.mask = Mask(dims[0], dims[1], dims[2], in.segments.geometry.spacing, 0);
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
  static const char* byName[] = {"segments", "plane", "curves", "surface"};
  in.choice.by = byName[int(p.by)];
  if (p.by == ResectBy::Segments) {
    if (p.removedSegments.empty()) throw std::invalid_argument("choose the segments to remove");
    in.choice.removedSegments = p.removedSegments;
  } else if (p.by == ResectBy::Plane) {
    auto* plane = MarkupsNode::SafeDownCast(p.planeID.empty() ? nullptr : scene_->nodeByID(p.planeID));
    if (!plane) throw std::invalid_argument("choose a resection plane (or create one)");
    in.plane = planeOf(*plane);
    in.choice.sources = {plane->name()};
  } else if (p.by == ResectBy::Surface) {
    MarkupsNode* handles = surfaceHandles(p.surfaceID.empty() ? nullptr : scene_->nodeByID(p.surfaceID));
    if (!handles) throw std::invalid_argument("choose a resection surface (or create one with New surface)");
    in.curvePoints = positionsOf(*handles);
    in.surfaceNormal = parseVec3(handles->attribute(attr::SurfaceNormal));
    Node* model = scene_->nodeByID(handles->attribute(attr::SurfaceModel));
    in.choice.sources = {model ? model->name() : handles->name()};
  } else {
    if (p.curveIDs.empty()) throw std::invalid_argument("choose the curves the resection follows");
    for (const std::string& id : p.curveIDs) {
      auto* c = MarkupsNode::SafeDownCast(scene_->nodeByID(id));
      if (!c || c->pointCount() == 0) throw std::invalid_argument("a chosen curve is missing or has no points");
      in.choice.sources.push_back(c->name());
      for (const ControlPoint& q : c->points()) in.curvePoints.push_back(q.position);
      if (liver && !madeOnSurface(c)) {
        const std::vector<std::string> w = checkCurveOnSurface(*c, liver->id());
        in.warnings.insert(in.warnings.end(), w.begin(), w.end());
      }
    }
  }
  if (liver) {
    // A cached mesh is copied; otherwise the task extracts it, off the GUI thread.
    const auto cached = surfaces_.find(liver->id());
    if (cached != surfaces_.end() && cached->second && cached->second->mtime == surfaceTime(liver))
      in.surface = cached->second->mesh;
    else
      in.surfaceSource = sourceOf(scene_, liver->id(), "liver");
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
    const ResectionSurface surface = p.by == ResectBy::Plane     ? ResectionSurface::fromPlane(in.plane)
                                     : p.by == ResectBy::Surface ? ResectionSurface::throughPoints(in.curvePoints, in.surfaceNormal)
                                                                 : ResectionSurface::fromPoints(in.curvePoints);
    const std::string what = p.by == ResectBy::Plane     ? "the plane '" + in.choice.sources.front() + "'"
                             : p.by == ResectBy::Surface ? "the surface '" + in.choice.sources.front() + "'"
                                                         : "the curves";
    try {
      r.resection = resectBySurface(in.liver, surface, p.side, tumour);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + ": " + e.what());
    }
  }
  progress.report(0.6, "volumes per segment and part surfaces");
  r.split = splitBySegment(r.resection, in.segments);
  if (in.surface.faceCount() > 0) {
    r.surfaces = partSurfaces(in.surface, r.resection);
  } else if (in.surfaceSource.isMesh() || in.surfaceSource.mask.mask.size() > 0) {
    progress.report(0.7, "liver surface");
    const TriMesh liver = fromPolyData(in.surfaceSource.isMesh() ? in.surfaceSource.mesh : surfaceOfMask(in.surfaceSource.mask));
    r.surfaces = partSurfaces(liver, r.resection);
  }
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
