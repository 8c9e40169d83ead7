#include "LandmarksLogic.h"

#include <set>

#include <vtkPolyData.h>

#include "MarkupsLogic.h"
#include "io/MarkupsIO.h"
#include "landmarks/PathLandmarks.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"

namespace hepatica {

namespace {
// Landmarks are stored in the model's coordinates: drawn under its transform.
void followModelTransform(MarkupsNode& node, const ModelNode& model) {
  const std::string id = model.referenceID(role::Transform);
  if (node.referenceID(role::Transform) == id) return;
  if (id.empty()) node.clearReferences(role::Transform);
  else node.setReference(role::Transform, id);
}
} // namespace

LandmarksLogic::LandmarksLogic(Scene* scene) : scene_(scene) {}
LandmarksLogic::~LandmarksLogic() = default;

std::vector<LandmarkTemplate> LandmarksLogic::templates() const {
  std::vector<LandmarkTemplate> all = builtInLandmarkTemplates();
  all.insert(all.end(), userTemplates_.begin(), userTemplates_.end());
  return all;
}

const LandmarkTemplate* LandmarksLogic::findTemplate(const std::string& id) const {
  for (const auto& t : userTemplates_)
    if (t.id == id) return &t;
  for (const auto& t : builtInLandmarkTemplates())
    if (t.id == id) return &t;
  return nullptr;
}

const LandmarkTemplate& LandmarksLogic::loadTemplate(const std::string& path) {
  const LandmarkTemplate t = loadLandmarkTemplate(path);
  addTemplate(t);
  return *findTemplate(t.id);
}

void LandmarksLogic::addTemplate(const LandmarkTemplate& t) {
  for (auto& u : userTemplates_)
    if (u.id == t.id) {
      u = t;
      return;
    }
  userTemplates_.push_back(t);
}

MarkupsNode* LandmarksLogic::createLandmarks(ModelNode* model, const LandmarkTemplate& t) {
  if (!scene_ || !model) return nullptr;
  UndoStep step(scene_, "New landmarks");
  MarkupsLogic markups(scene_);
  MarkupsNode* node = markups.createMarkups(MarkupsNode::Type::PointList, scene_->uniqueName(model->name() + " landmarks"));
  ModifyScope batch(node);
  node->setReference(role::LandmarksOf, model->id());
  followModelTransform(*node, *model);
  applyTemplate(*node, t);
  if (auto* d = MarkupsDisplayNode::SafeDownCast(node->displayNode())) d->setLabelsVisible(true);
  return node;
}

ModelNode* LandmarksLogic::modelOf(const MarkupsNode* landmarks) const {
  return landmarks && scene_ ? ModelNode::SafeDownCast(scene_->nodeByID(landmarks->referenceID(role::LandmarksOf)))
                             : nullptr;
}

std::vector<MarkupsNode*> LandmarksLogic::landmarksOf(const ModelNode* model) const {
  std::vector<MarkupsNode*> out;
  if (!scene_ || !model) return out;
  for (auto* n : scene_->nodesOfType<MarkupsNode>())
    if (n->referenceID(role::LandmarksOf) == model->id()) out.push_back(n);
  return out;
}

const LandmarkTemplate* LandmarksLogic::templateOf(const MarkupsNode* landmarks) const {
  return landmarks ? findTemplate(landmarks->attribute(kTemplateAttribute)) : nullptr;
}

const SurfaceLocator* LandmarksLogic::surfaceOf(const ModelNode* model) const {
  if (!model || !model->polyData() || model->polyData()->GetNumberOfPolys() == 0) return nullptr;
  vtkPolyData* poly = model->polyData();
  CachedLocator& c = locators_[model->id()];
  if (!c.locator || c.locator->surface() != poly || c.mtime != poly->GetMTime()) {
    try {
      c.locator = std::make_unique<SurfaceLocator>(poly);
    } catch (const std::invalid_argument&) {
      c.locator.reset();
      return nullptr;
    }
    c.mtime = poly->GetMTime();
  }
  return c.locator.get();
}

bool LandmarksLogic::editable(const MarkupsNode* node, int index) const {
  return node && !node->locked() && index >= 0 && index < node->pointCount() && !node->point(index).locked;
}

int LandmarksLogic::placeNext(MarkupsNode* node, const Vec3& lps) {
  const int index = node ? nextUnplaced(*node) : -1;
  return index >= 0 && place(node, index, lps) ? index : -1;
}

bool LandmarksLogic::place(MarkupsNode* node, int index, const Vec3& lps) {
  ModelNode* model = modelOf(node);
  const SurfaceLocator* surface = surfaceOf(model);
  if (!editable(node, index) || !surface) return false;
  UndoStep step(scene_, "Place landmark");
  step.save(node);
  ModifyScope batch(node);
  followModelTransform(*node, *model);
  placeOnSurface(*node, index, *surface, worldPointToNode(model, lps));
  return true;
}

bool LandmarksLogic::moveDragged(MarkupsNode* node, int index, const Vec3& world) {
  if (!node || !node->hasAttribute(kTemplateAttribute) || !modelOf(node)) return false;
  place(node, index, world);
  return true; // a landmark never leaves its surface, even when the move is refused
}

bool LandmarksLogic::confirm(MarkupsNode* node, int index) {
  if (!editable(node, index) || node->point(index).status != PositionStatus::Preview) return false;
  UndoStep step(scene_, "Accept proposal");
  step.save(node);
  node->setPointStatus(index, PositionStatus::Defined);
  return true;
}

int LandmarksLogic::confirmAll(MarkupsNode* node) {
  if (!node) return 0;
  UndoStep step(scene_, "Accept proposals");
  int n = 0;
  for (int i = 0; i < node->pointCount(); ++i)
    if (editable(node, i) && node->point(i).status == PositionStatus::Preview) {
      step.save(node);
      node->setPointStatus(i, PositionStatus::Defined);
      ++n;
    }
  return n;
}

bool LandmarksLogic::skip(MarkupsNode* node, int index) {
  if (!editable(node, index) || landmarkState(*node, index) == LandmarkState::Skipped) return false;
  UndoStep step(scene_, "Skip landmark");
  step.save(node);
  ModifyScope batch(node);
  node->setPointStatus(index, PositionStatus::Undefined);
  clearSurfaceBinding(*node, index);
  setSkipped(*node, node->point(index).label, true);
  return true;
}

bool LandmarksLogic::unplace(MarkupsNode* node, int index) {
  if (!editable(node, index) || landmarkState(*node, index) == LandmarkState::Unplaced) return false;
  UndoStep step(scene_, "Clear landmark");
  step.save(node);
  ModifyScope batch(node);
  node->setPointStatus(index, PositionStatus::Undefined);
  clearSurfaceBinding(*node, index);
  setSkipped(*node, node->point(index).label, false);
  return true;
}

bool LandmarksLogic::remove(MarkupsNode* node, int index) {
  if (!editable(node, index)) return false;
  UndoStep step(scene_, "Delete landmark");
  step.save(node);
  ModifyScope batch(node);
  setSkipped(*node, node->point(index).label, false);
  clearSurfaceBinding(*node, index);
  node->removePoint(index);
  return true;
}

bool LandmarksLogic::rename(MarkupsNode* node, int index, const std::string& label) {
  if (!editable(node, index) || label.empty() || node->point(index).label == label) return false;
  const int other = node->pointIndexByLabel(label);
  if (other >= 0 && other != index) return false; // labels pair landmarks across livers: keep them unique
  UndoStep step(scene_, "Rename landmark");
  step.save(node);
  ModifyScope batch(node);
  const bool skipped = isSkipped(*node, node->point(index).label);
  setSkipped(*node, node->point(index).label, false);
  node->setPointLabel(index, label);
  if (skipped) setSkipped(*node, label, true);
  return true;
}

int LandmarksLogic::propose(MarkupsNode* node, const ProposalOptions& options) {
  ModelNode* model = modelOf(node);
  const LandmarkTemplate* t = templateOf(node);
  const SurfaceLocator* surface = surfaceOf(model);
  if (!node || node->locked() || !t || !surface) return 0;
  const auto proposals = proposeLandmarks(model->polyData(), *t, options);
  UndoStep step(scene_, "Propose landmarks");
  int n = 0;
  for (const auto& p : proposals) {
    const int i = node->pointIndexByLabel(p.label);
    if (!p.valid() || !editable(node, i) || landmarkState(*node, i) != LandmarkState::Unplaced) continue;
    step.save(node);
    placeOnSurface(*node, i, *surface, p.point.position, /*proposed=*/true);
    ++n;
  }
  return n;
}

std::vector<MarkupsNode*> LandmarksLogic::pathCurvesFor(const MarkupsNode* node) const {
  ModelNode* model = modelOf(node);
  const LandmarkTemplate* t = templateOf(node);
  if (!model || !t) return {};
  std::set<std::string> names;
  for (const auto& d : t->landmarks)
    if (!d.fromPath.empty()) names.insert(d.fromPath.value("path", ""));
  std::vector<MarkupsNode*> ofModel, named;
  for (MarkupsNode* n : scene_->nodesOfType<MarkupsNode>()) {
    const bool curve = n->type() == MarkupsNode::Type::OpenCurve || n->type() == MarkupsNode::Type::ClosedCurve;
    if (!curve || !names.count(n->name()) || n->pointCount() == 0) continue;
    (n->attribute("resection.liver") == model->id() ? ofModel : named).push_back(n);
  }
  return ofModel.empty() ? named : ofModel;
}

int LandmarksLogic::placeOnPaths(MarkupsNode* node, const std::vector<MarkupsNode*>& curves,
                                 const PathLandmarkOptions& options) {
  ModelNode* model = modelOf(node);
  const LandmarkTemplate* t = templateOf(node);
  const SurfaceLocator* surface = surfaceOf(model);
  if (!node || node->locked() || !t || !surface || curves.empty()) return 0;
  // A curve's points are in its own node's coordinates, the surface in the
  // model's: under different transforms they differ by both.
  std::vector<SurfaceCurve> paths;
  for (const MarkupsNode* c : curves) {
    SurfaceCurve path = curveFromMarkups(*c);
    for (Vec3& p : path.points) p = worldPointToNode(model, nodePointToWorld(c, p));
    paths.push_back(std::move(path));
  }
  std::vector<LandmarkProposal> onPaths;
  placeOnResectionPaths(onPaths, model->polyData(), *t, paths, options);
  UndoStep step(scene_, "Landmarks on the resection paths");
  int n = 0;
  for (const auto& p : onPaths) {
    const int i = node->pointIndexByLabel(p.label);
    if (!p.valid() || !editable(node, i)) continue;
    const LandmarkState state = landmarkState(*node, i);
    if (state != LandmarkState::Unplaced && state != LandmarkState::Proposed) continue;
    step.save(node);
    placeOnSurface(*node, i, *surface, p.point.position, /*proposed=*/true);
    ++n;
  }
  return n;
}

FrameChoice LandmarksLogic::proposalFrame(const MarkupsNode* node, ProposalFrame requested,
                                          const ModelNode* pairedWith) const {
  ModelNode* model = modelOf(node);
  if (!model || !model->polyData()) return {requested, 0, 0, {}};
  if (pairedWith && pairedWith != model && pairedWith->polyData() && pairedWith->polyData()->GetNumberOfPolys() > 0)
    return choosePairFrame(model->polyData(), pairedWith->polyData(), requested);
  return chooseProposalFrame(model->polyData(), requested);
}

std::vector<ProposalDistance> LandmarksLogic::proposalDistances(const MarkupsNode* node,
                                                                const ProposalOptions& options) const {
  ModelNode* model = modelOf(node);
  const LandmarkTemplate* t = templateOf(node);
  if (!t || !surfaceOf(model)) return {};
  return hepatica::proposalDistances(proposeLandmarks(model->polyData(), *t, options), *node);
}

void LandmarksLogic::save(MarkupsNode* node, const std::string& path) { MarkupsLogic::save({node}, path); }

MarkupsNode* LandmarksLogic::load(const std::string& path, ModelNode* model) {
  auto nodes = io::readMarkups(path);
  vtkSmartPointer<MarkupsNode> node = nodes.front();
  const SurfaceLocator* surface = surfaceOf(model);
  if (!surface) throw io::IOError(path, "the model to attach the landmarks to has no triangle surface");
  UndoStep step(scene_, "Load landmarks");
  node->setName(scene_->uniqueName(node->name()));
  node->setReference(role::LandmarksOf, model->id());
  followModelTransform(*node, *model);
  if (const LandmarkTemplate* t = templateOf(node)) applyTemplate(*node, *t);
  for (int i = 0; i < node->pointCount(); ++i) {
    const PositionStatus s = node->point(i).status;
    if (s == PositionStatus::Undefined) continue;
    const auto b = surfaceBinding(*node, i);
    bool fresh = false;
    if (b) {
      try {
        const Vec3 q = surfacePosition(model->polyData(), b->cell, b->bary), &p = node->point(i).position;
        fresh = std::abs(q[0] - p[0]) + std::abs(q[1] - p[1]) + std::abs(q[2] - p[2]) < 1e-6;
      } catch (const std::out_of_range&) {
      }
    }
    if (!fresh) placeOnSurface(*node, i, *surface, node->point(i).position, s == PositionStatus::Preview);
  }
  scene_->addNode(node);
  auto* display = MarkupsDisplayNode::SafeDownCast(node->ensureDisplayNode());
  if (display) {
    display->setLabelsVisible(true);
    io::applyStoredDisplay(*node, *display);
  }
  return node;
}

} // namespace hepatica
