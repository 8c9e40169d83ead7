#include "views/ThreeDDisplayableManagers.h"

#include <sstream>

#include <QCoreApplication>
#include <QFutureWatcher>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkImageData.h>
#include <vtkLabeledDataMapper.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>
#include <vtkSphereSource.h>
#include <vtkStringArray.h>
#include <vtkTextProperty.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "editing/LabelRegion.h"
#include "mesh/LabelSurface.h"
#include "views/ViewUtils.h"

namespace hepatica {

// --- models -------------------------------------------------------------------

ModelDisplayableManager::~ModelDisplayableManager() {
  for (auto& [n, e] : actors_) {
    renderer_->RemoveViewProp(e.actor);
    renderer_->RemoveViewProp(e.scalarBar);
  }
}

bool ModelDisplayableManager::handles(Node* node) const { return ModelNode::SafeDownCast(node); }

void ModelDisplayableManager::addNode(Node* node) {
  Entry& e = actors_[node];
  e.actor = vtkSmartPointer<vtkActor>::New();
  vtkNew<vtkPolyDataMapper> mapper;
  e.actor->SetMapper(mapper);
  vtkNew<vtkMatrix4x4> m;
  e.actor->SetUserMatrix(m);
  renderer_->AddViewProp(e.actor);
  e.scalarBar = vtkSmartPointer<vtkScalarBarActor>::New();
  e.scalarBar->SetNumberOfLabels(5);
  e.scalarBar->SetMaximumWidthInPixels(90);
  e.scalarBar->SetPosition(0.88, 0.1);
  e.scalarBar->SetWidth(0.1);
  e.scalarBar->SetHeight(0.8);
  e.scalarBar->SetLabelFormat("%.1f");
  e.scalarBar->UnconstrainedFontSizeOn();
  e.scalarBar->GetLabelTextProperty()->SetFontSize(12);
  e.scalarBar->GetTitleTextProperty()->SetFontSize(13);
  e.scalarBar->VisibilityOff();
  e.scalarBar->PickableOff();
  renderer_->AddViewProp(e.scalarBar);
  updateNode(node);
}

void ModelDisplayableManager::removeNode(Node* node) {
  auto it = actors_.find(node);
  if (it == actors_.end()) return;
  renderer_->RemoveViewProp(it->second.actor);
  renderer_->RemoveViewProp(it->second.scalarBar);
  actors_.erase(it);
}

namespace {
// Colours a mapper by the named point or cell array, or switches colouring off.
void applyScalars(vtkPolyDataMapper* mapper, vtkPolyData* mesh, const ModelDisplayNode* d) {
  const std::string& name = d->activeScalars();
  vtkDataArray* array = nullptr;
  bool pointData = true;
  if (!name.empty() && mesh) {
    array = mesh->GetPointData()->GetArray(name.c_str());
    if (!array) array = mesh->GetCellData()->GetArray(name.c_str()), pointData = false;
  }
  if (!array) {
    mapper->ScalarVisibilityOff();
    return;
  }
  auto r = d->scalarRange();
  if (r[0] > r[1]) array->GetRange(r.data(), 0);
  mapper->ScalarVisibilityOn();
  if (pointData) mapper->SetScalarModeToUsePointFieldData();
  else mapper->SetScalarModeToUseCellFieldData();
  mapper->SelectColorArray(name.c_str());
  mapper->SetLookupTable(makeColorMap(d->colorMap(), r[0], r[1]));
  mapper->UseLookupTableScalarRangeOff();
  mapper->SetScalarRange(r[0], r[1]);
}
} // namespace

void ModelDisplayableManager::updateNode(Node* node) {
  auto* model = ModelNode::SafeDownCast(node);
  Entry& entry = actors_.at(node);
  vtkActor* actor = entry.actor;
  entry.scalarBar->SetVisibility(false);
  auto* d = model->modelDisplay();
  vtkPolyData* mesh = model->polyData();
  const bool visible = d && d->visibleIn(view_) && mesh && mesh->GetNumberOfPoints() > 0;
  actor->SetVisibility(visible);
  actor->SetPickable(visible);
  if (!visible) return;
  auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper());
  if (mapper->GetInput() != mesh) mapper->SetInputData(mesh);
  nodeToWorld(model, actor->GetUserMatrix());
  actor->GetUserMatrix()->Modified();
  const auto& c = d->color();
  vtkProperty* p = actor->GetProperty();
  p->SetColor(c[0], c[1], c[2]);
  p->SetOpacity(d->opacity());
  p->SetEdgeVisibility(d->edgesVisible());
  p->SetEdgeColor(0.2, 0.2, 0.2);
  applyScalars(mapper, mesh, d);
  if (d->scalarBarVisible() && mapper->GetScalarVisibility()) {
    entry.scalarBar->SetLookupTable(mapper->GetLookupTable());
    entry.scalarBar->SetTitle(d->scalarBarTitle().c_str());
    entry.scalarBar->SetVisibility(true);
  }
}

// --- segmentations --------------------------------------------------------------

// What the surfaces are built from, copied on the GUI thread so that the
// worker never reads layers the user is painting into.
struct SegmentationSurfaceDisplayableManager::Snapshot {
  std::vector<vtkSmartPointer<vtkImageData>> layers;
  std::vector<Segment> segments;
  ImageGeometry geometry;
};

struct SegmentationSurfaceDisplayableManager::Entry {
  std::map<std::string, vtkSmartPointer<vtkActor>> actors; // by segment ID
  std::string builtFrom;     // content key of the shown (or building) surfaces
  bool hasSurfaces = false;  // something was shown once
  QTimer* timer = nullptr;
  QFutureWatcher<Surfaces>* watcher = nullptr;
  std::shared_ptr<Progress> progress; // cancels the running build
  bool again = false;        // content changed while building
};

namespace {
// Changes to the voxels, the segment list or the grid need new surfaces;
// colour, opacity and visibility changes do not.
std::string contentKey(const SegmentationNode& seg) {
  std::ostringstream key;
  for (int i = 0; i < seg.layerCount(); ++i) key << seg.layer(i) << ':' << seg.layer(i)->GetMTime() << ';';
  for (const Segment& s : seg.segments()) key << s.id << '@' << s.layer << '/' << s.labelValue << ';';
  const ImageGeometry& g = seg.geometry();
  for (int a = 0; a < 3; ++a) key << g.origin[a] << ',' << g.spacing[a] << ',' << g.direction[a][0] << ','
                                  << g.direction[a][1] << ',' << g.direction[a][2] << ';';
  return key.str();
}

size_t gridVoxels(const SegmentationNode& seg) {
  int d[3];
  seg.dimensions(d);
  return size_t(d[0]) * size_t(d[1]) * size_t(d[2]);
}
} // namespace

SegmentationSurfaceDisplayableManager::SegmentationSurfaceDisplayableManager(vtkRenderer* renderer,
                                                                             std::function<void(bool)> arrived,
                                                                             std::string view)
    : renderer_(renderer), arrived_(std::move(arrived)), view_(std::move(view)),
      guard_(std::make_unique<QObject>()) {}

SegmentationSurfaceDisplayableManager::~SegmentationSurfaceDisplayableManager() {
  for (auto& [n, e] : entries_) {
    if (e->progress) e->progress->cancel();
    if (e->watcher) e->watcher->waitForFinished();
    for (auto& [id, actor] : e->actors) renderer_->RemoveViewProp(actor);
  }
}

bool SegmentationSurfaceDisplayableManager::handles(Node* node) const {
  return SegmentationNode::SafeDownCast(node);
}

void SegmentationSurfaceDisplayableManager::addNode(Node* node) {
  auto e = std::make_unique<Entry>();
  e->timer = new QTimer(guard_.get());
  e->timer->setSingleShot(true);
  e->timer->setInterval(kDebounceMs);
  QObject::connect(e->timer, &QTimer::timeout, guard_.get(), [this, node] {
    auto it = entries_.find(node);
    if (it != entries_.end()) launch(node, *it->second);
  });
  entries_[node] = std::move(e);
  updateNode(node);
}

void SegmentationSurfaceDisplayableManager::removeNode(Node* node) {
  auto it = entries_.find(node);
  if (it == entries_.end()) return;
  Entry& e = *it->second;
  for (auto& [id, actor] : e.actors) renderer_->RemoveViewProp(actor);
  delete e.timer;
  if (e.watcher) {
    // Let a running build finish on its own; its result is dropped.
    if (e.progress) e.progress->cancel();
    QObject::disconnect(e.watcher, nullptr, guard_.get(), nullptr);
    QObject::connect(e.watcher, &QFutureWatcherBase::finished, e.watcher, &QObject::deleteLater);
    if (e.watcher->isFinished()) e.watcher->deleteLater();
  }
  entries_.erase(it);
}

void SegmentationSurfaceDisplayableManager::updateNode(Node* node) {
  auto* seg = SegmentationNode::SafeDownCast(node);
  Entry& e = *entries_.at(node);
  auto* d = SegmentationDisplayNode::SafeDownCast(seg->displayNode());
  const bool visible = d && d->visibleIn(view_) && d->visible3D() && seg->hasGrid();
  if (visible) {
    const std::string key = contentKey(*seg);
    if (key != e.builtFrom) {
      e.builtFrom = key;
      schedule(node, e);
    }
  }
  updateActors(node, e);
}

void SegmentationSurfaceDisplayableManager::updateActors(Node* node, Entry& e) {
  auto* seg = SegmentationNode::SafeDownCast(node);
  auto* d = SegmentationDisplayNode::SafeDownCast(seg->displayNode());
  const bool visible = d && d->visibleIn(view_) && d->visible3D() && seg->hasGrid();
  vtkNew<vtkMatrix4x4> toWorld;
  nodeToWorld(seg, toWorld);
  for (auto it = e.actors.begin(); it != e.actors.end();) {
    const Segment* s = seg->segment(it->first);
    if (!s) {
      renderer_->RemoveViewProp(it->second);
      it = e.actors.erase(it);
      continue;
    }
    vtkActor* actor = it->second;
    vtkPolyData* mesh = vtkPolyData::SafeDownCast(actor->GetMapper()->GetInput());
    actor->SetVisibility(visible && mesh && mesh->GetNumberOfPoints() > 0);
    actor->GetProperty()->SetColor(s->color[0], s->color[1], s->color[2]);
    if (d) actor->GetProperty()->SetOpacity(d->opacity());
    actor->GetUserMatrix()->DeepCopy(toWorld);
    ++it;
  }
}

SegmentationSurfaceDisplayableManager::Surfaces
SegmentationSurfaceDisplayableManager::build(const Snapshot& snapshot, Progress& progress) {
  Surfaces out;
  const size_t n = snapshot.segments.size();
  for (size_t i = 0; i < n; ++i) {
    const Segment& s = snapshot.segments[i];
    Progress part = progress.sub(double(i) / n, double(i + 1) / n);
    vtkSmartPointer<vtkPolyData> surface;
    if (s.layer >= 0 && s.layer < int(snapshot.layers.size())) {
      // Three voxels of margin: room for the mask smoothing's kernel.
      CroppedMask crop = cropLabel(snapshot.layers[s.layer], snapshot.geometry, s.labelValue, 3);
      if (crop.mask) surface = surfaceFromMask(crop.mask, crop.geometry, LabelSurfaceOptions{}, part);
    }
    out.emplace_back(s.id, surface);
  }
  return out;
}

void SegmentationSurfaceDisplayableManager::schedule(Node* node, Entry& e) {
  auto* seg = SegmentationNode::SafeDownCast(node);
  const size_t voxels = gridVoxels(*seg);
  if (voxels <= kInstantVoxels || (voxels <= kBackgroundVoxels && !e.hasSurfaces)) {
    // Small label maps (and the first surfaces of medium ones): at once, no copies.
    if (e.progress) e.progress->cancel();
    Snapshot snap;
    for (int i = 0; i < seg->layerCount(); ++i) snap.layers.emplace_back(seg->layer(i));
    snap.segments = seg->segments();
    snap.geometry = seg->geometry();
    show(node, e, build(snap, noProgress()));
    return;
  }
  if (e.progress) e.progress->cancel(); // stale: the content changed again
  e.timer->start();
}

void SegmentationSurfaceDisplayableManager::launch(Node* node, Entry& e) {
  if (e.watcher && e.watcher->isRunning()) {
    e.again = true; // the running build was cancelled; start anew when it returns
    return;
  }
  auto* seg = SegmentationNode::SafeDownCast(node);
  auto snap = std::make_shared<Snapshot>();
  for (int i = 0; i < seg->layerCount(); ++i) {
    auto copy = vtkSmartPointer<vtkImageData>::New();
    copy->DeepCopy(seg->layer(i));
    snap->layers.push_back(copy);
  }
  snap->segments = seg->segments();
  snap->geometry = seg->geometry();
  e.progress = std::make_shared<Progress>();
  e.again = false;
  if (!e.watcher) {
    e.watcher = new QFutureWatcher<Surfaces>(guard_.get());
    QObject::connect(e.watcher, &QFutureWatcherBase::finished, guard_.get(),
                     [this, node] { onBuilt(node); });
  }
  auto progress = e.progress;
  e.watcher->setFuture(QtConcurrent::run([snap, progress]() -> Surfaces {
    try {
      return build(*snap, *progress);
    } catch (const std::exception&) {
      return {}; // cancelled (or failed): nothing to show, a newer build follows
    }
  }));
}

void SegmentationSurfaceDisplayableManager::onBuilt(Node* node) {
  auto it = entries_.find(node);
  if (it == entries_.end()) return;
  Entry& e = *it->second;
  // A cancelled build is stale: the content changed since it started.
  const bool cancelled = e.progress && e.progress->isCancelled();
  if (!cancelled) {
    const bool first = !e.hasSurfaces;
    show(node, e, e.watcher->result());
    if (arrived_) arrived_(first);
  }
  if (e.again || (cancelled && !e.timer->isActive())) launch(node, e);
}

void SegmentationSurfaceDisplayableManager::show(Node* node, Entry& e, const Surfaces& surfaces) {
  for (const auto& [id, mesh] : surfaces) {
    vtkSmartPointer<vtkActor>& actor = e.actors[id];
    if (!actor) {
      actor = vtkSmartPointer<vtkActor>::New();
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->ScalarVisibilityOff();
      actor->SetMapper(mapper);
      vtkNew<vtkMatrix4x4> m;
      actor->SetUserMatrix(m);
      renderer_->AddViewProp(actor);
    }
    vtkSmartPointer<vtkPolyData> shown = mesh ? mesh : vtkSmartPointer<vtkPolyData>::New();
    vtkPolyDataMapper::SafeDownCast(actor->GetMapper())->SetInputData(shown);
    e.hasSurfaces |= shown->GetNumberOfPoints() > 0;
  }
  updateActors(node, e);
}

void SegmentationSurfaceDisplayableManager::waitForSurfaces() {
  for (bool busy = true; busy;) {
    busy = false;
    for (auto& [n, e] : entries_) {
      if (e->timer->isActive()) {
        e->timer->stop();
        launch(n, *e);
      }
      if (e->watcher && e->watcher->isRunning()) busy = true;
    }
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  }
  QCoreApplication::processEvents();
}

// --- markups ------------------------------------------------------------------

struct MarkupsDisplayableManager::Entry {
  vtkNew<vtkPolyData> points;
  vtkNew<vtkSphereSource> sphere;
  vtkNew<vtkGlyph3DMapper> glyphs;
  vtkNew<vtkActor> glyphActor;
  vtkNew<vtkLabeledDataMapper> labelMapper;
  vtkNew<vtkActor2D> labelActor;
  vtkNew<vtkPolyData> curve;
  vtkNew<vtkTubeFilter> tube;
  vtkNew<vtkPolyDataMapper> curveMapper;
  vtkNew<vtkActor> curveActor;

  Entry() {
    sphere->SetThetaResolution(16);
    sphere->SetPhiResolution(12);
    glyphs->SetSourceConnection(sphere->GetOutputPort());
    glyphs->SetInputData(points);
    glyphs->ScalingOff();
    glyphs->SetScalarModeToUsePointData();
    glyphActor->SetMapper(glyphs);
    glyphActor->PickableOff();
    labelMapper->SetInputData(points);
    labelMapper->SetLabelModeToLabelFieldData();
    labelMapper->SetFieldDataName("labels");
    labelMapper->GetLabelTextProperty()->SetFontSize(14);
    labelMapper->GetLabelTextProperty()->ShadowOn();
    labelMapper->GetLabelTextProperty()->BoldOff();
    labelMapper->GetLabelTextProperty()->ItalicOff();
    labelActor->SetMapper(labelMapper);
    labelActor->PickableOff();
    tube->SetInputData(curve);
    tube->SetNumberOfSides(8);
    tube->CappingOn();
    curveMapper->SetInputConnection(tube->GetOutputPort());
    curveMapper->ScalarVisibilityOff();
    curveActor->SetMapper(curveMapper);
    curveActor->PickableOff();
  }
};

MarkupsDisplayableManager::MarkupsDisplayableManager(vtkRenderer* renderer, std::string view)
    : renderer_(renderer), view_(std::move(view)) {}

vtkActor* MarkupsDisplayableManager::glyphActor(Node* node) const {
  auto it = entries_.find(node);
  return it == entries_.end() || !it->second->glyphActor->GetVisibility() ? nullptr : it->second->glyphActor.Get();
}

MarkupsDisplayableManager::~MarkupsDisplayableManager() {
  for (auto& [n, e] : entries_) {
    renderer_->RemoveViewProp(e->glyphActor);
    renderer_->RemoveViewProp(e->labelActor);
    renderer_->RemoveViewProp(e->curveActor);
  }
}

bool MarkupsDisplayableManager::pick(double x, double y, double tolerance, MarkupsNode*& node, int& index) const {
  double best = tolerance * tolerance;
  bool found = false;
  for (const auto& [n, e] : entries_) {
    auto* m = MarkupsNode::SafeDownCast(n);
    auto* d = m->displayNode();
    if (!d || !d->visibleIn(view_) || m->locked()) continue;
    vtkNew<vtkMatrix4x4> toWorld;
    nodeToWorld(m, toWorld);
    for (int i = 0; i < m->pointCount(); ++i) {
      const ControlPoint& p = m->point(i);
      if (p.status == PositionStatus::Undefined || !p.visible || p.locked) continue;
      const Vec3 w = transformPoint(toWorld, p.position);
      renderer_->SetWorldPoint(w[0], w[1], w[2], 1);
      renderer_->WorldToDisplay();
      double s[3];
      renderer_->GetDisplayPoint(s);
      const double d2 = (s[0] - x) * (s[0] - x) + (s[1] - y) * (s[1] - y);
      if (d2 <= best) best = d2, node = m, index = i, found = true;
    }
  }
  return found;
}

bool MarkupsDisplayableManager::handles(Node* node) const { return MarkupsNode::SafeDownCast(node); }

void MarkupsDisplayableManager::addNode(Node* node) {
  auto e = std::make_unique<Entry>();
  renderer_->AddViewProp(e->glyphActor);
  renderer_->AddViewProp(e->labelActor);
  renderer_->AddViewProp(e->curveActor);
  entries_[node] = std::move(e);
  updateNode(node);
}

void MarkupsDisplayableManager::removeNode(Node* node) {
  auto it = entries_.find(node);
  if (it == entries_.end()) return;
  renderer_->RemoveViewProp(it->second->glyphActor);
  renderer_->RemoveViewProp(it->second->labelActor);
  renderer_->RemoveViewProp(it->second->curveActor);
  entries_.erase(it);
}

void MarkupsDisplayableManager::updateNode(Node* node) {
  auto* m = MarkupsNode::SafeDownCast(node);
  Entry& e = *entries_.at(node);
  auto* d = MarkupsDisplayNode::SafeDownCast(m->displayNode());
  const bool visible = d && d->visibleIn(view_);
  vtkNew<vtkPoints> pts;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  colors->SetName("colors");
  vtkNew<vtkStringArray> labels;
  labels->SetName("labels");
  vtkNew<vtkPoints> curvePts;
  // Control points are in the node's coordinates: drawn where its parent
  // transform puts them, like models.
  vtkNew<vtkMatrix4x4> toWorld;
  nodeToWorld(m, toWorld);
  for (const ControlPoint& p : m->points()) {
    if (p.status == PositionStatus::Undefined) continue;
    const Vec3 world = transformPoint(toWorld, p.position);
    curvePts->InsertNextPoint(world.data());
    if (!p.visible || !d) continue;
    pts->InsertNextPoint(world.data());
    const Color& c = p.selected ? d->selectedColor() : d->color();
    colors->InsertNextTuple3(c[0] * 255, c[1] * 255, c[2] * 255);
    labels->InsertNextValue(p.label);
  }
  e.points->SetPoints(pts);
  e.points->GetPointData()->SetScalars(colors);
  e.points->GetPointData()->AddArray(labels);
  e.points->Modified();
  const double size = d ? d->glyphSize() : 4.0;
  e.sphere->SetRadius(size / 2);
  e.glyphActor->SetVisibility(visible && pts->GetNumberOfPoints() > 0);
  e.labelActor->SetVisibility(visible && d->labelsVisible() && pts->GetNumberOfPoints() > 0);
  if (d) e.labelMapper->GetLabelTextProperty()->SetColor(d->color()[0], d->color()[1], d->color()[2]);

  const bool closed = m->type() == MarkupsNode::Type::ClosedCurve;
  const bool isCurve = closed || m->type() == MarkupsNode::Type::OpenCurve;
  const vtkIdType n = curvePts->GetNumberOfPoints();
  vtkNew<vtkCellArray> line;
  if (isCurve && n >= 2) {
    line->InsertNextCell(static_cast<int>(n + (closed && n > 2 ? 1 : 0)));
    for (vtkIdType i = 0; i < n; ++i) line->InsertCellPoint(i);
    if (closed && n > 2) line->InsertCellPoint(0);
  }
  e.curve->SetPoints(curvePts);
  e.curve->SetLines(line);
  e.curve->Modified();
  e.tube->SetRadius(size / 6);
  e.curveActor->SetVisibility(visible && line->GetNumberOfCells() > 0);
  if (d) e.curveActor->GetProperty()->SetColor(d->color()[0], d->color()[1], d->color()[2]);
}

} // namespace hepatica
