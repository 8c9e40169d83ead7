#include "views/SliceView.h"

#include <cmath>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCornerAnnotation.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkImageReslice.h>
#include <vtkMatrix4x4.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "views/DisplayableManager.h"
#include "views/SliceDisplayableManagers.h"
#include "views/ViewUtils.h"

namespace hepatica {

namespace {
constexpr double kCameraDistance = 1000; // parallel projection: any distance works
constexpr double kClickTolerancePx = 3;
constexpr double kPickTolerancePx = 6;
} // namespace

const std::vector<WindowLevelPreset>& SliceView::windowLevelPresets() {
  static const std::vector<WindowLevelPreset> presets{
      {"abdomen", 400, 40}, {"liver", 150, 90}, {"bone", 1800, 400}, {"lung", 1500, -600}};
  return presets;
}

std::string SliceView::orientationName(Orientation o) {
  switch (o) {
    case Orientation::Axial: return "axial";
    case Orientation::Sagittal: return "sagittal";
    case Orientation::Coronal: return "coronal";
  }
  return "axial";
}

SliceView::SliceView(Orientation orientation, QWidget* parent)
    : VtkOpenGLWidget(parent), orientation_(orientation), viewName_(orientationName(orientation)) {
  setObjectName(QString::fromStdString(viewName_));
  // All interaction is handled here from Qt events (testable with QTest).
  setForwardEventsToVtk(false);
  interactor()->SetInteractorStyle(nullptr);
  switch (orientation) {
    case Orientation::Axial: u_ = {1, 0, 0}, v_ = {0, -1, 0}, a_ = {0, 0, 1}; break;
    case Orientation::Coronal: u_ = {1, 0, 0}, v_ = {0, 0, 1}, a_ = {0, 1, 0}; break;
    case Orientation::Sagittal: u_ = {0, 1, 0}, v_ = {0, 0, 1}, a_ = {1, 0, 0}; break;
  }
  sliceToLPS_ = vtkSmartPointer<vtkMatrix4x4>::New();
  updateSliceMatrix();

  renderer()->SetBackground(0, 0, 0);
  vtkCamera* cam = renderer()->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(0, 0, kCameraDistance);
  cam->SetViewUp(0, 1, 0);
  cam->SetParallelScale(100);

  managers_ = std::make_unique<DisplayableManagerGroup>([this] { requestRender(); });
  auto volumes = std::make_unique<SliceVolumeDisplayableManager>(this);
  volumes_ = volumes.get();
  managers_->addManager(std::move(volumes));
  managers_->addManager(std::make_unique<SliceSegmentationDisplayableManager>(this));
  managers_->addManager(std::make_unique<SliceModelDisplayableManager>(this));
  auto markups = std::make_unique<SliceMarkupsDisplayableManager>(this);
  markups_ = markups.get();
  managers_->addManager(std::move(markups));

  crosshairLines_ = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPolyDataMapper> chMapper;
  chMapper->SetInputData(crosshairLines_);
  crosshair_ = vtkSmartPointer<vtkActor>::New();
  crosshair_->SetMapper(chMapper);
  crosshair_->GetProperty()->SetColor(1.0, 0.85, 0.2);
  crosshair_->GetProperty()->SetOpacity(0.7);
  crosshair_->GetProperty()->LightingOff();
  crosshair_->PickableOff();
  crosshair_->VisibilityOff();
  renderer()->AddViewProp(crosshair_);

  annotation_ = vtkSmartPointer<vtkCornerAnnotation>::New();
  annotation_->SetMaximumFontSize(14);
  annotation_->SetMinimumFontSize(10);
  annotation_->GetTextProperty()->SetColor(0.9, 0.9, 0.6);
  annotation_->GetTextProperty()->ShadowOn();
  renderer()->AddViewProp(annotation_);
}

SliceView::~SliceView() {
  // Managers remove their props from the renderer while it still exists.
  managers_.reset();
}

void SliceView::setScene(Scene* scene) {
  managers_->setScene(scene);
  onBackgroundMaybeChanged();
  requestRender();
}

Scene* SliceView::scene() const { return managers_->scene(); }

void SliceView::setSliceCursor(SliceCursor* cursor) {
  if (cursor_) disconnect(cursor_, nullptr, this, nullptr);
  cursor_ = cursor;
  if (cursor_) connect(cursor_, &SliceCursor::changed, this, &SliceView::onCursorChanged);
  updateCrosshair();
}

vtkMatrix4x4* SliceView::sliceToLPS() const { return sliceToLPS_; }

void SliceView::updateSliceMatrix() {
  const Vec3 n = cross(u_, v_);
  for (int r = 0; r < 3; ++r) {
    sliceToLPS_->SetElement(r, 0, u_[r]);
    sliceToLPS_->SetElement(r, 1, v_[r]);
    sliceToLPS_->SetElement(r, 2, n[r]);
    sliceToLPS_->SetElement(r, 3, a_[r] * offset_);
  }
  sliceToLPS_->Modified();
}

void SliceView::setSliceOffset(double mm) {
  if (mm == offset_) return;
  offset_ = mm;
  updateSliceMatrix();
  // Only the reslice axes' translation changes: one slice is recomputed.
  managers_->sliceChanged();
  requestRender();
  emit sliceChanged(offset_);
}

double SliceView::sliceSpacing() const {
  VolumeNode* bg = backgroundVolume();
  return bg ? spacingAlongAxis(ijkToWorld(bg, bg->geometry()), a_) : 1.0;
}

void SliceView::scrollSlices(int n) {
  const double step = sliceSpacing();
  double lattice0 = 0; // offset of a voxel-centre plane
  if (VolumeNode* bg = backgroundVolume()) lattice0 = dot(transformPoint(ijkToWorld(bg, bg->geometry()), {0, 0, 0}), a_);
  const double k = std::round((offset_ - lattice0) / step);
  setSliceOffset(lattice0 + (k + n) * step);
}

int SliceView::sliceIndex() const {
  VolumeNode* bg = backgroundVolume();
  if (!bg || !bg->imageData()) return 0;
  auto toWorld = ijkToWorld(bg, bg->geometry());
  vtkNew<vtkMatrix4x4> toIJK;
  vtkMatrix4x4::Invert(toWorld, toIJK);
  const auto b = bg->physicalBounds();
  const Vec3 centre{(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  const Vec3 onPlane = add(centre, scale(a_, offset_ - dot(centre, a_)));
  return static_cast<int>(std::lround(transformPoint(toIJK, onPlane)[axisMostAligned(toWorld, a_)]));
}

int SliceView::sliceCount() const {
  VolumeNode* bg = backgroundVolume();
  if (!bg || !bg->imageData()) return 0;
  return bg->imageData()->GetDimensions()[axisMostAligned(ijkToWorld(bg, bg->geometry()), a_)];
}

void SliceView::jumpTo(const Vec3& lps) { setSliceOffset(dot(lps, a_)); }

void SliceView::fitToVolume() {
  VolumeNode* bg = backgroundVolume();
  if (!bg) return;
  const auto b = bg->physicalBounds();
  const Vec3 centre{(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  setSliceOffset(dot(centre, a_));
  scrollSlices(0); // snap to a voxel-centre plane
  fitCamera();
}

void SliceView::fitCamera() {
  VolumeNode* bg = backgroundVolume();
  if (!bg || !bg->imageData()) return;
  // Hull of the voxels (not their centres) projected on the plane.
  auto toWorld = ijkToWorld(bg, bg->geometry());
  int ext[6];
  bg->imageData()->GetExtent(ext);
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (int c = 0; c < 8; ++c) {
    Vec3 ijk{ext[(c & 1) ? 1 : 0] + ((c & 1) ? 0.5 : -0.5), ext[(c & 2) ? 3 : 2] + ((c & 2) ? 0.5 : -0.5),
             ext[(c & 4) ? 5 : 4] + ((c & 4) ? 0.5 : -0.5)};
    const Vec3 p = transformPoint(toWorld, ijk);
    umin = std::min(umin, dot(p, u_)), umax = std::max(umax, dot(p, u_));
    vmin = std::min(vmin, dot(p, v_)), vmax = std::max(vmax, dot(p, v_));
  }
  const double aspect = height() > 0 ? double(width()) / height() : 1.0;
  vtkCamera* cam = renderer()->GetActiveCamera();
  const double cu = (umin + umax) / 2, cv = (vmin + vmax) / 2;
  cam->SetFocalPoint(cu, cv, 0);
  cam->SetPosition(cu, cv, kCameraDistance);
  cam->SetViewUp(0, 1, 0);
  cam->SetParallelScale(std::max((vmax - vmin) / 2, (umax - umin) / 2 / aspect) * 1.02);
  userMovedCamera_ = false;
  requestRender();
}

void SliceView::resizeGL(int w, int h) {
  VtkOpenGLWidget::resizeGL(w, h);
  if (!userMovedCamera_) fitCamera();
}

std::array<double, 2> SliceView::widgetToWorld(const QPointF& pos) const {
  // Continuous coordinates: Qt's y runs down from the top edge, VTK's up
  // from the bottom edge; the parallel camera makes depth irrelevant.
  const double dpr = devicePixelRatioF();
  vtkRenderer* ren = renderer();
  ren->SetDisplayPoint(pos.x() * dpr, (height() - pos.y()) * dpr, 0);
  ren->DisplayToWorld();
  double w[4];
  ren->GetWorldPoint(w);
  if (w[3] != 0) w[0] /= w[3], w[1] /= w[3];
  return {w[0], w[1]};
}

Vec3 SliceView::widgetToLPS(const QPointF& pos) const {
  const auto w = widgetToWorld(pos);
  return add(add(scale(u_, w[0]), scale(v_, w[1])), scale(a_, offset_));
}

QPointF SliceView::lpsToWidget(const Vec3& lps) const {
  const double dpr = devicePixelRatioF();
  vtkRenderer* ren = renderer();
  ren->SetWorldPoint(dot(lps, u_), dot(lps, v_), 0, 1);
  ren->WorldToDisplay();
  double d[3];
  ren->GetDisplayPoint(d);
  return {d[0] / dpr, height() - d[1] / dpr};
}

VolumeNode* SliceView::backgroundVolume() const { return volumes_->background(); }

void SliceView::setBackgroundVolumeID(const std::string& id) {
  backgroundID_ = id;
  if (scene())
    if (Node* n = scene()->nodeByID(id)) volumes_->updateNode(n);
  onBackgroundMaybeChanged();
  requestRender();
}

void SliceView::onBackgroundMaybeChanged() {
  if (!managers_) return; // during destruction
  VolumeNode* bg = backgroundVolume();
  const std::string id = bg ? bg->id() : std::string();
  if (id == lastBackgroundID_) return;
  lastBackgroundID_ = id;
  fitToVolume(); // like Slicer on loading a volume
  managers_->sliceChanged(); // slab width depends on the new spacing
  emit backgroundChanged();
}

vtkAlgorithmOutput* SliceView::backgroundOutputPort() const {
  ImageLayerProp* L = volumes_->layerOf(backgroundVolume());
  return L ? L->layer.reslice()->GetOutputPort() : nullptr;
}

vtkImageProperty* SliceView::backgroundProperty() const {
  ImageLayerProp* L = volumes_->layerOf(backgroundVolume());
  return L ? L->property.Get() : nullptr;
}

void SliceView::setCrosshairVisible(bool on) {
  crosshairVisible_ = on;
  updateCrosshair();
}

void SliceView::onCursorChanged(const Vec3& lps, const QString& source) {
  if (source.toStdString() != viewName_) jumpTo(lps);
  updateCrosshair();
}

void SliceView::updateCrosshair() {
  const bool show = crosshairVisible_ && cursor_ && cursor_->isSet();
  crosshair_->SetVisibility(show);
  if (show) {
    const double u = dot(cursor_->position(), u_), v = dot(cursor_->position(), v_), z = layerZ::Crosshair;
    const double far = 1e5;
    vtkNew<vtkPoints> pts;
    pts->InsertNextPoint(u - far, v, z);
    pts->InsertNextPoint(u + far, v, z);
    pts->InsertNextPoint(u, v - far, z);
    pts->InsertNextPoint(u, v + far, z);
    vtkNew<vtkCellArray> lines;
    const vtkIdType h[2] = {0, 1}, vert[2] = {2, 3};
    lines->InsertNextCell(2, h);
    lines->InsertNextCell(2, vert);
    crosshairLines_->SetPoints(pts);
    crosshairLines_->SetLines(lines);
    crosshairLines_->Modified();
  }
  requestRender();
}

QString SliceView::annotationText() const {
  QString text = QString::fromStdString(viewName_);
  if (VolumeNode* bg = backgroundVolume()) {
    text += QString("\nSlice %1/%2  %3 mm").arg(sliceIndex() + 1).arg(sliceCount()).arg(offset_, 0, 'f', 1);
    if (auto* d = bg->volumeDisplay()) text += QString("\nW %1 L %2").arg(d->window()).arg(d->level());
  }
  return text;
}

void SliceView::updateAnnotation() {
  QString name = QString::fromStdString(viewName_);
  name[0] = name[0].toUpper();
  annotation_->SetText(2, name.toUtf8().constData());
  VolumeNode* bg = backgroundVolume();
  const QString pos = bg ? QString("Slice %1/%2  %3 mm").arg(sliceIndex() + 1).arg(sliceCount()).arg(offset_, 0, 'f', 1)
                         : QString();
  annotation_->SetText(0, pos.toUtf8().constData());
  auto* d = bg ? bg->volumeDisplay() : nullptr;
  const QString wl = d ? QString("W %1  L %2").arg(d->window()).arg(d->level()) : QString();
  annotation_->SetText(1, wl.toUtf8().constData());
}

void SliceView::prepareRender() {
  managers_->prepareRender();
  updateAnnotation();
  renderer()->GetActiveCamera()->SetClippingRange(1, 2 * kCameraDistance);
}

// --- interaction --------------------------------------------------------------

void SliceView::mousePressEvent(QMouseEvent* e) {
  setFocus();
  pressPos_ = lastPos_ = e->position();
  moved_ = false;
  drag_ = Drag::None;
  if (e->button() == Qt::LeftButton) {
    if (placementMode_ || beginPointDrag(e->position())) return;
    drag_ = Drag::WindowLevel;
    VolumeNode* bg = backgroundVolume();
    if (auto* d = bg ? bg->volumeDisplay() : nullptr) startWindow_ = d->window(), startLevel_ = d->level();
  } else if (e->button() == Qt::RightButton) {
    drag_ = Drag::Zoom;
    startScale_ = renderer()->GetActiveCamera()->GetParallelScale();
  } else if (e->button() == Qt::MiddleButton) {
    drag_ = Drag::Pan;
  }
}

void SliceView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  if ((pos - pressPos_).manhattanLength() > kClickTolerancePx) moved_ = true;
  switch (drag_) {
    case Drag::WindowLevel: if (moved_) applyWindowLevelDrag(pos); break;
    case Drag::Zoom: zoomDrag(pos); break;
    case Drag::Pan: panDrag(pos); break;
    case Drag::Point:
      if (moved_ && dragNode_) {
        const Vec3 world = widgetToLPS(pos);
        if (!mover_ || !mover_(dragNode_, dragPoint_, world, viewName_))
          dragNode_->setPointPosition(dragPoint_, worldPointToNode(dragNode_, world));
      }
      break;
    case Drag::None:
      if ((e->modifiers() & Qt::ShiftModifier) && cursor_)
        cursor_->setPosition(widgetToLPS(pos), QString::fromStdString(viewName_));
      break;
  }
  lastPos_ = pos;
}

void SliceView::mouseReleaseEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton) {
    if (placementMode_) {
      emit pointPlaced(widgetToLPS(e->position()), QString::fromStdString(viewName_));
    } else if (drag_ == Drag::Point) {
      if (scene()) scene()->undoStack().endStep();
      dragNode_ = nullptr;
    } else if (drag_ == Drag::WindowLevel && !moved_ && cursor_) {
      cursor_->setPosition(widgetToLPS(e->position()), QString::fromStdString(viewName_));
    }
  }
  drag_ = Drag::None;
}

void SliceView::wheelEvent(QWheelEvent* e) {
  wheelAccumulator_ += e->angleDelta().y();
  const int steps = static_cast<int>(wheelAccumulator_ / 120);
  wheelAccumulator_ -= steps * 120;
  if (steps != 0) scrollSlices(steps);
  e->accept();
}

void SliceView::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_Up: case Qt::Key_PageUp: scrollSlices(1); break;
    case Qt::Key_Down: case Qt::Key_PageDown: scrollSlices(-1); break;
    default: e->ignore(); return;
  }
  e->accept();
}

void SliceView::applyWindowLevelDrag(const QPointF& pos) {
  VolumeNode* bg = backgroundVolume();
  auto* d = bg ? bg->volumeDisplay() : nullptr;
  if (!d) return;
  // Sensitivity proportional to the starting window: fine for narrow windows.
  const double perPixel = std::max(startWindow_, 1.0) / 200.0;
  const QPointF delta = pos - pressPos_;
  d->setWindowLevel(std::max(1.0, startWindow_ + delta.x() * perPixel), startLevel_ - delta.y() * perPixel);
}

bool SliceView::beginPointDrag(const QPointF& pos) {
  if (!scene()) return false;
  const auto w = widgetToWorld(pos);
  const double mmPerPx = 2 * renderer()->GetActiveCamera()->GetParallelScale() / std::max(1, height());
  MarkupsNode* node = nullptr;
  int index = -1;
  if (!markups_->pick(w[0], w[1], kPickTolerancePx * mmPerPx, node, index)) return false;
  scene()->undoStack().beginStep("Move control point");
  scene()->undoStack().saveState(node);
  dragNode_ = node;
  dragPoint_ = index;
  drag_ = Drag::Point;
  return true;
}

void SliceView::zoomDrag(const QPointF& pos) {
  // Drag up to zoom in, down to zoom out.
  renderer()->GetActiveCamera()->SetParallelScale(startScale_ * std::pow(1.01, pos.y() - pressPos_.y()));
  userMovedCamera_ = true;
  requestRender();
}

void SliceView::panDrag(const QPointF& pos) {
  const auto a = widgetToWorld(lastPos_), b = widgetToWorld(pos);
  vtkCamera* cam = renderer()->GetActiveCamera();
  double f[3], p[3];
  cam->GetFocalPoint(f);
  cam->GetPosition(p);
  const double du = a[0] - b[0], dv = a[1] - b[1];
  cam->SetFocalPoint(f[0] + du, f[1] + dv, f[2]);
  cam->SetPosition(p[0] + du, p[1] + dv, p[2]);
  userMovedCamera_ = true;
  requestRender();
}

} // namespace hepatica
