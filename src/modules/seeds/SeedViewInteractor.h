#pragma once
// Seed editing on the slice views while the Seeds module places seeds: an
// event filter on each SliceView. A left press on a seed of the current list
// drags it (one undo step, no new seed); Delete/Backspace over a view removes
// the seed under the mouse pointer. Everything else goes on to the view, so
// a click elsewhere still places a seed through SliceView::pointPlaced.
#include <functional>

#include <QObject>
#include <QPointF>
#include <QPointer>

namespace hepatica {

class MarkupsNode;
class SeedsLogic;
class SliceView;

class SeedViewInteractor : public QObject {
  Q_OBJECT
public:
  using CurrentList = std::function<MarkupsNode*()>;
  SeedViewInteractor(SeedsLogic* logic, CurrentList current, QObject* parent = nullptr);

  /// Starts filtering the events of `view`.
  void attach(SliceView* view);
  /// Active: the Seeds module is shown (Delete works). Placing: clicks
  /// place seeds, so presses on a seed drag it here (outside placement the
  /// view drags markups itself).
  void setActive(bool on) { active_ = on; }
  void setPlacing(bool on) { placing_ = on; }

  /// The seed of `seeds` drawn at `pos` in `view` (within its glyph or 6 px,
  /// on the shown slice), or -1.
  static int pick(const SliceView& view, const MarkupsNode& seeds, const QPointF& pos);

signals:
  /// A drag ended (moved = the seed changed) or a seed was deleted from a view.
  void seedMoved(int index);
  void seedDeleted(int index);

protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  bool onPress(SliceView* view, const QPointF& pos);
  bool onKey(SliceView* view, int key);

  SeedsLogic* logic_;
  CurrentList current_;
  QPointer<SliceView> dragView_;
  int dragIndex_ = -1;
  bool active_ = false;
  bool placing_ = false;
};

} // namespace hepatica
