#include "views/ThreeDView.h"

#include <QMouseEvent>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkImageProperty.h>
#include <vtkImageSlice.h>
#include <vtkImageSliceMapper.h>
#include <vtkRenderer.h>

#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"
#include "views/DisplayableManager.h"
#include "views/SliceView.h"
#include "views/ThreeDDisplayableManagers.h"
#include "views/ViewUtils.h"

namespace hepatica {

namespace {
constexpr double kPointPickTolerancePx = 8;
constexpr double kClickTolerancePx = 3;
} // namespace

ThreeDView::ThreeDView(QWidget* parent) : ThreeDView("3d", parent) {}

ThreeDView::ThreeDView(const std::string& viewName, QWidget* parent)
    : VtkOpenGLWidget(parent), viewName_(viewName) {
  setObjectName(QString::fromStdString(viewName_));
  vtkRenderer* ren = renderer();
  ren->GradientBackgroundOn();
  ren->SetBackground(0.06, 0.06, 0.12);  // bottom
  ren->SetBackground2(0.45, 0.50, 0.65); // top
  managers_ = std::make_unique<DisplayableManagerGroup>([this] { requestRender(); });
  managers_->addManager(std::make_unique<ModelDisplayableManager>(ren, viewName_));
  // Surfaces meshed in the background frame the camera when they first appear.
  auto surfaces = std::make_unique<SegmentationSurfaceDisplayableManager>(ren, [this](bool firstTime) {
    if (firstTime) renderer()->ResetCamera();
    requestRender();
  }, viewName_);
  segmentSurfaces_ = surfaces.get();
  managers_->addManager(std::move(surfaces));
  auto markups = std::make_unique<MarkupsDisplayableManager>(ren, viewName_);
  markups_ = markups.get();
  managers_->addManager(std::move(markups));
  setCameraPreset(CameraPreset::Anterior);
}

void ThreeDView::prepareRender() {
  // The first content frames the camera (like Slicer on load). Done at
  // render time: computing bounds runs the surface pipelines.
  if (!cameraInitialized_) setCameraPreset(CameraPreset::Anterior);
}

ThreeDView::~ThreeDView() { managers_.reset(); }

void ThreeDView::setScene(Scene* scene) {
  cameraInitialized_ = false;
  managers_->setScene(scene);
  requestRender();
}

Scene* ThreeDView::scene() const { return managers_->scene(); }

void ThreeDView::waitForSegmentSurfaces() {
  segmentSurfaces_->waitForSurfaces();
  requestRender();
}

void ThreeDView::resetCamera() {
  renderer()->ResetCamera();
  noteCameraFramed();
  requestRender();
}

void ThreeDView::noteCameraFramed() {
  // Once the camera framed real content, automatic framing stops.
  double b[6];
  renderer()->ComputeVisiblePropBounds(b);
  if (b[0] <= b[1]) cameraInitialized_ = true;
}

void ThreeDView::setCameraPreset(CameraPreset preset) {
  // Directions in LPS from the focal point to the camera, and view-up.
  double dir[3] = {0, -1, 0}, up[3] = {0, 0, 1};
  switch (preset) {
    case CameraPreset::Anterior: dir[1] = -1; break;
    case CameraPreset::Posterior: dir[1] = 1; break;
    case CameraPreset::Left: dir[0] = 1, dir[1] = 0; break;
    case CameraPreset::Right: dir[0] = -1, dir[1] = 0; break;
    case CameraPreset::Superior: dir[1] = 0, dir[2] = 1, up[1] = -1, up[2] = 0; break;
    case CameraPreset::Inferior: dir[1] = 0, dir[2] = -1, up[1] = -1, up[2] = 0; break;
  }
  vtkCamera* cam = renderer()->GetActiveCamera();
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(dir);
  cam->SetViewUp(up);
  renderer()->ResetCamera();
  noteCameraFramed();
  requestRender();
}

bool ThreeDView::pickSurface(const QPointF& pos, Vec3& lps) {
  vtkNew<vtkCellPicker> picker;
  picker->SetTolerance(0.0005);
  const double dpr = devicePixelRatioF();
  if (!picker->Pick(pos.x() * dpr, (height() - pos.y()) * dpr, 0, renderer())) return false;
  double p[3];
  picker->GetPickPosition(p);
  lps = {p[0], p[1], p[2]};
  return true;
}

QPointF ThreeDView::worldToWidget(const Vec3& lps) const {
  vtkRenderer* ren = renderer();
  ren->SetWorldPoint(lps[0], lps[1], lps[2], 1);
  ren->WorldToDisplay();
  double d[3];
  ren->GetDisplayPoint(d);
  const double dpr = devicePixelRatioF();
  return {d[0] / dpr, height() - d[1] / dpr};
}

void ThreeDView::addSliceView(SliceView* view) {
  SlicePlane plane;
  plane.view = view;
  plane.actor = vtkSmartPointer<vtkImageSlice>::New();
  vtkNew<vtkImageSliceMapper> mapper;
  mapper->SliceAtFocalPointOff();
  mapper->SliceFacesCameraOff();
  mapper->BorderOn();
  plane.actor->SetMapper(mapper);
  plane.actor->PickableOff();
  // The slice view owns the plane's placement matrix and updates it in place.
  plane.actor->SetUserMatrix(view->sliceToLPS());
  renderer()->AddViewProp(plane.actor);
  planes_.push_back(plane);
  const size_t index = planes_.size() - 1;
  // The plane shows the slice view's current image (slice, W/L, colour map):
  // follow its renders.
  connect(view, &SliceView::rendered, this, [this] { if (slicePlanesVisible_) requestRender(); });
  connect(view, &SliceView::backgroundChanged, this, [this, index] { bindSlicePlane(planes_[index]); });
  bindSlicePlane(planes_.back());
}

void ThreeDView::bindSlicePlane(SlicePlane& plane) {
  auto* mapper = vtkImageSliceMapper::SafeDownCast(plane.actor->GetMapper());
  vtkAlgorithmOutput* port = plane.view ? plane.view->backgroundOutputPort() : nullptr;
  if (port) {
    mapper->SetInputConnection(port);
    plane.actor->SetProperty(plane.view->backgroundProperty());
  }
  plane.actor->SetVisibility(slicePlanesVisible_ && port);
  requestRender();
}

void ThreeDView::setSlicePlanesVisible(bool on) {
  slicePlanesVisible_ = on;
  for (auto& p : planes_) bindSlicePlane(p);

}

void ThreeDView::mousePressEvent(QMouseEvent* e) {
  setFocus();
  if (placementMode_ && e->button() == Qt::LeftButton) {
    placing_ = true;
    pressPos_ = e->position();
    return; // no rotation while placing
  }
  if (e->button() == Qt::LeftButton && beginPointDrag(e->position())) return;
  VtkOpenGLWidget::mousePressEvent(e);
}

void ThreeDView::mouseMoveEvent(QMouseEvent* e) {
  if (placing_) return;
  if (dragNode_) {
    if ((e->position() - pressPos_).manhattanLength() > kClickTolerancePx) dragPointTo(e->position());
    return;
  }
  VtkOpenGLWidget::mouseMoveEvent(e);
}

void ThreeDView::mouseReleaseEvent(QMouseEvent* e) {
  if (placing_ && e->button() == Qt::LeftButton) {
    placing_ = false;
    Vec3 lps;
    if ((e->position() - pressPos_).manhattanLength() <= kClickTolerancePx && pickSurface(e->position(), lps))
      emit pointPlaced(lps, QString::fromStdString(viewName_));
    return;
  }
  if (dragNode_ && e->button() == Qt::LeftButton) {
    dragNode_ = nullptr;
    if (scene()) scene()->undoStack().endStep();
    return;
  }
  VtkOpenGLWidget::mouseReleaseEvent(e);
}

bool ThreeDView::beginPointDrag(const QPointF& pos) {
  if (!scene()) return false;
  const double dpr = devicePixelRatioF();
  MarkupsNode* node = nullptr;
  int index = -1;
  if (!markups_->pick(pos.x() * dpr, (height() - pos.y()) * dpr, kPointPickTolerancePx * dpr, node, index))
    return false;
  scene()->undoStack().beginStep("Move control point");
  scene()->undoStack().saveState(node);
  dragNode_ = node;
  dragPoint_ = index;
  pressPos_ = pos;
  return true;
}

void ThreeDView::dragPointTo(const QPointF& pos) {
  // The point slides over the surfaces; off the surfaces it stays put.
  Vec3 world;
  if (!pickSurface(pos, world)) return;
  if (!mover_ || !mover_(dragNode_, dragPoint_, world, viewName_))
    dragNode_->setPointPosition(dragPoint_, worldPointToNode(dragNode_, world));
}

} // namespace hepatica
