#include "SeedViewInteractor.h"

#include <algorithm>
#include <cmath>

#include <QCursor>
#include <QKeyEvent>
#include <QMouseEvent>

#include "SeedsLogic.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/TransformNode.h"
#include "scene/VectorMath.h"
#include "views/SliceView.h"

namespace hepatica {

namespace {
constexpr double kPickTolerancePx = 6; // as SliceView's own markup picking
} // namespace

SeedViewInteractor::SeedViewInteractor(SeedsLogic* logic, CurrentList current, QObject* parent)
    : QObject(parent), logic_(logic), current_(std::move(current)) {}

void SeedViewInteractor::attach(SliceView* view) {
  if (view) view->installEventFilter(this);
}

int SeedViewInteractor::pick(const SliceView& view, const MarkupsNode& seeds, const QPointF& pos) {
  auto* display = MarkupsDisplayNode::SafeDownCast(seeds.displayNode());
  if (display && !display->visibleIn(view.viewName())) return -1;
  const double glyphMM = display ? display->glyphSize() / 2 : 0;
  const double half = view.sliceSpacing() / 2 + 1e-6;
  int best = -1;
  double bestDist = 1e300;
  for (int i = 0; i < seeds.pointCount(); ++i) {
    const ControlPoint& p = seeds.point(i);
    const Vec3 w = nodePointToWorld(&seeds, p.position);  // the views draw seeds at world positions
    if (!p.visible || std::abs(dot(w, view.scrollAxis()) - view.sliceOffset()) > half) continue;
    const QPointF at = view.lpsToWidget(w);
    const Vec3& u = view.axisU();
    const QPointF rim = view.lpsToWidget({w[0] + glyphMM * u[0], w[1] + glyphMM * u[1], w[2] + glyphMM * u[2]});
    const double tolerance = std::max(kPickTolerancePx, std::hypot(rim.x() - at.x(), rim.y() - at.y()));
    const double dist = std::hypot(at.x() - pos.x(), at.y() - pos.y());
    if (dist <= tolerance && dist < bestDist) best = i, bestDist = dist;
  }
  return best;
}

bool SeedViewInteractor::onPress(SliceView* view, const QPointF& pos) {
  MarkupsNode* seeds = current_();
  const int index = seeds ? pick(*view, *seeds, pos) : -1;
  if (index < 0 || !logic_->beginDrag(seeds, index)) return false;
  view->setFocus();
  dragView_ = view;
  dragIndex_ = index;
  return true;
}

bool SeedViewInteractor::onKey(SliceView* view, int key) {
  if (key != Qt::Key_Delete && key != Qt::Key_Backspace) return false;
  MarkupsNode* seeds = current_();
  const int index = seeds ? pick(*view, *seeds, view->mapFromGlobal(QCursor::pos())) : -1;
  if (index < 0 || logic_->removeSeeds(seeds, {index}) == 0) return false;
  emit seedDeleted(index);
  return true;
}

bool SeedViewInteractor::eventFilter(QObject* watched, QEvent* event) {
  auto* view = qobject_cast<SliceView*>(watched);
  if (!view || !active_) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* e = static_cast<QMouseEvent*>(event);
      return placing_ && e->button() == Qt::LeftButton && onPress(view, e->position());
    }
    case QEvent::MouseMove:
      if (!logic_->dragging() || view != dragView_) return false;
      logic_->dragTo(view->widgetToLPS(static_cast<QMouseEvent*>(event)->position()));
      return true;
    case QEvent::MouseButtonRelease: {
      if (!logic_->dragging() || view != dragView_) return false;
      auto* e = static_cast<QMouseEvent*>(event);
      logic_->dragTo(view->widgetToLPS(e->position()));
      if (logic_->endDrag()) emit seedMoved(dragIndex_);
      dragView_ = nullptr;
      return true; // not a click that places a seed
    }
    case QEvent::KeyPress: return onKey(view, static_cast<QKeyEvent*>(event)->key());
    default: return false;
  }
}

} // namespace hepatica
