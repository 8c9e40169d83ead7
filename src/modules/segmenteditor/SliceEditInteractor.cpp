#include "SliceEditInteractor.h"

#include <cmath>

#include <QEvent>
#include <QMouseEvent>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "SegmentEditorLogic.h"
#include "scene/SegmentationNode.h"
#include "views/SliceView.h"
#include "views/ViewUtils.h"

namespace hepatica {

namespace {
// Above the markups (0.5), below the crosshair (0.6): see layerZ in the views.
constexpr double kOutlineZ = 0.55;
constexpr double kClickTolerancePx = 3;
constexpr int kCircleSegments = 64;
} // namespace

SliceEditInteractor::SliceEditInteractor(SegmentEditorLogic* logic, QObject* parent)
    : QObject(parent), logic_(logic) {
  setObjectName(QStringLiteral("sliceEditInteractor"));
}

void SliceEditInteractor::recordDab(std::chrono::steady_clock::time_point start) {
  dabTimes_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  // Also as a dynamic property, readable without linking this plugin (tests).
  setProperty("dabTimesMs", QVariant::fromValue(QList<double>(dabTimes_.begin(), dabTimes_.end())));
}

SliceEditInteractor::~SliceEditInteractor() { detach(); }

void SliceEditInteractor::attach(const std::vector<SliceView*>& views) {
  detach();
  for (SliceView* v : views) {
    ViewProps p;
    p.view = v;
    p.lines = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(p.lines);
    p.actor = vtkSmartPointer<vtkActor>::New();
    p.actor->SetMapper(mapper);
    p.actor->GetProperty()->LightingOff();
    p.actor->GetProperty()->SetLineWidth(1.5);
    p.actor->PickableOff();
    p.actor->VisibilityOff();
    v->renderer()->AddViewProp(p.actor);
    v->installEventFilter(this);
    v->setMouseTracking(true); // hover moves draw the brush outline
    views_.push_back(p);
  }
}

void SliceEditInteractor::detach() {
  if (logic_->inStroke()) emit edited(logic_->endStroke());
  for (ViewProps& p : views_)
    if (p.view) {
      p.view->removeEventFilter(this);
      p.view->renderer()->RemoveViewProp(p.actor);
      p.view->requestRender();
    }
  views_.clear();
  active_ = nullptr;
  polygon_.clear();
}

void SliceEditInteractor::setTool(Tool tool) {
  if (logic_->inStroke()) emit edited(logic_->endStroke());
  tool_ = tool;
  polygon_.clear();
  active_ = nullptr;
  for (ViewProps& p : views_) hideOutline(p.view);
}

void SliceEditInteractor::setScissors(PolygonRegion region, PolygonExtent extent, EditAction action) {
  region_ = region, extent_ = extent, scissorsAction_ = action;
}

SliceEditInteractor::ViewProps* SliceEditInteractor::propsOf(SliceView* view) {
  for (ViewProps& p : views_)
    if (p.view == view) return &p;
  return nullptr;
}

Vec3 SliceEditInteractor::toNode(const Vec3& world) const { return worldPointToNode(logic_->segmentation(), world); }

Vec3 SliceEditInteractor::normalToNode(const Vec3& n) const {
  const Vec3 o = toNode({0, 0, 0}), t = toNode(n);
  return sub(t, o);
}

bool SliceEditInteractor::eventFilter(QObject* watched, QEvent* event) {
  auto* view = qobject_cast<SliceView*>(watched);
  if (!view || tool_ == Tool::None) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: return onPress(view, static_cast<QMouseEvent*>(event));
    case QEvent::MouseMove: return onMove(view, static_cast<QMouseEvent*>(event));
    case QEvent::MouseButtonRelease: return onRelease(view, static_cast<QMouseEvent*>(event));
    case QEvent::Leave: hideOutline(view); return false;
    default: return false;
  }
}

bool SliceEditInteractor::onPress(SliceView* view, QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || (e->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier))) return false;
  if (!logic_->hasTarget()) {
    emit message(tr("Choose a segmentation and a segment to edit first."));
    return false;
  }
  active_ = view;
  pressPos_ = lastPos_ = e->position();
  moved_ = false;
  const Vec3 world = view->widgetToLPS(e->position());
  if (brushTool()) {
    const auto start = std::chrono::steady_clock::now();
    logic_->beginStroke(tool_ == Tool::Paint ? EditAction::Paint : EditAction::Erase, toNode(world),
                        normalToNode(view->scrollAxis()));
    recordDab(start);
    showBrush(view, e->position());
  } else if (tool_ == Tool::Scissors) {
    polygon_ = {world};
    polygonPx_ = {e->position()};
    showPolygon(view);
  }
  return true;
}

bool SliceEditInteractor::onMove(SliceView* view, QMouseEvent* e) {
  const QPointF pos = e->position();
  if (!active_ || view != active_) {
    if (brushTool()) showBrush(view, pos);
    return false; // hover: the view keeps its shift-move cursor
  }
  if ((pos - pressPos_).manhattanLength() > kClickTolerancePx) moved_ = true;
  const Vec3 world = view->widgetToLPS(pos);
  if (brushTool()) {
    const auto start = std::chrono::steady_clock::now();
    logic_->continueStroke(toNode(world));
    recordDab(start);
    showBrush(view, pos);
  } else if (tool_ == Tool::Scissors) {
    if ((pos - polygonPx_.back()).manhattanLength() >= 2) {
      polygon_.push_back(world);
      polygonPx_.push_back(pos);
      showPolygon(view);
    }
  }
  lastPos_ = pos;
  return true;
}

bool SliceEditInteractor::onRelease(SliceView* view, QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || !active_) return false;
  active_ = nullptr;
  size_t changed = 0;
  if (brushTool()) {
    changed = logic_->endStroke();
  } else if (tool_ == Tool::Scissors) {
    std::vector<Vec3> polygon;
    for (const Vec3& p : polygon_) polygon.push_back(toNode(p));
    changed = logic_->cut(polygon, normalToNode(view->scrollAxis()), region_, extent_, scissorsAction_);
    if (polygon.size() < 3) emit message(tr("Draw a closed outline: drag with the left button."));
    polygon_.clear();
    hideOutline(view);
  } else if (tool_ == Tool::Islands) {
    if (!moved_) {
      changed = logic_->removeIslandAt(toNode(view->widgetToLPS(e->position())));
      if (changed == 0) emit message(tr("No island of the segment there."));
    }
  }
  emit edited(changed);
  return true;
}

void SliceEditInteractor::showBrush(SliceView* view, const QPointF& pos) {
  ViewProps* p = propsOf(view);
  if (!p) return;
  const Vec3 c = view->widgetToLPS(pos);
  const double u = dot(c, view->axisU()), v = dot(c, view->axisV());
  const double r = logic_->brushDiameterMM() / 2;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> cells;
  cells->InsertNextCell(kCircleSegments + 1);
  for (int i = 0; i <= kCircleSegments; ++i) {
    const double a = 2 * M_PI * i / kCircleSegments;
    cells->InsertCellPoint(pts->InsertNextPoint(u + r * std::cos(a), v + r * std::sin(a), kOutlineZ));
  }
  p->lines->SetPoints(pts);
  p->lines->SetLines(cells);
  p->lines->Modified();
  if (tool_ == Tool::Erase) p->actor->GetProperty()->SetColor(0.3, 0.85, 1.0);
  else p->actor->GetProperty()->SetColor(1.0, 0.9, 0.3);
  p->actor->VisibilityOn();
  view->requestRender();
}

void SliceEditInteractor::showPolygon(SliceView* view) {
  ViewProps* p = propsOf(view);
  if (!p) return;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> cells;
  cells->InsertNextCell(static_cast<int>(polygon_.size() + 1));
  for (const Vec3& w : polygon_) cells->InsertCellPoint(pts->InsertNextPoint(dot(w, view->axisU()), dot(w, view->axisV()), kOutlineZ));
  cells->InsertCellPoint(0); // closed, as it will be cut
  p->lines->SetPoints(pts);
  p->lines->SetLines(cells);
  p->lines->Modified();
  p->actor->GetProperty()->SetColor(1.0, 0.4, 0.9);
  p->actor->VisibilityOn();
  view->requestRender();
}

void SliceEditInteractor::hideOutline(SliceView* view) {
  if (ViewProps* p = propsOf(view); p && p->actor->GetVisibility()) {
    p->actor->VisibilityOff();
    view->requestRender();
  }
}

} // namespace hepatica
