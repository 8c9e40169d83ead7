#pragma once
// Mouse input of the Segment Editor on the slice views, through a Qt event
// filter (the views need no editing code): left-drag paints or erases with
// the brush, draws a scissors polygon, or clicks an island away. Other
// buttons, the wheel and shift-move keep navigating. While a brush tool is
// on, its outline follows the pointer.
#include <chrono>
#include <vector>

#include <QObject>
#include <QPointF>
#include <QPointer>
#include <vtkSmartPointer.h>

#include "editing/SegmentEditing.h"
#include "scene/ImageGeometry.h"

class vtkActor;
class vtkPolyData;
class QMouseEvent;

namespace hepatica {

class SegmentEditorLogic;
class SliceView;

class SliceEditInteractor : public QObject {
  Q_OBJECT
public:
  enum class Tool { None, Paint, Erase, Scissors, Islands };

  explicit SliceEditInteractor(SegmentEditorLogic* logic, QObject* parent = nullptr);
  ~SliceEditInteractor() override;

  /// Starts listening to these views (and drawing outlines in them).
  void attach(const std::vector<SliceView*>& views);
  void detach();
  bool attached() const { return !views_.empty(); }

  void setTool(Tool tool);
  Tool tool() const { return tool_; }
  void setScissors(PolygonRegion region, PolygonExtent extent, EditAction action);

  /// Wall time of each brush dab (edit + overlay update, without the
  /// render), in ms, since the last clear: the editor's latency figure.
  /// Also the dynamic property "dabTimesMs" (QList<double>).
  const std::vector<double>& dabTimesMs() const { return dabTimes_; }
  void clearDabTimes() { dabTimes_.clear(); }

signals:
  /// An edit ended (stroke, cut, island); `changed` voxels.
  void edited(qulonglong changed);
  void message(const QString& text);

protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  struct ViewProps {
    QPointer<SliceView> view;
    vtkSmartPointer<vtkPolyData> lines;
    vtkSmartPointer<vtkActor> actor;
  };
  bool onPress(SliceView* view, QMouseEvent* e);
  bool onMove(SliceView* view, QMouseEvent* e);
  bool onRelease(SliceView* view, QMouseEvent* e);
  ViewProps* propsOf(SliceView* view);
  /// The segmentation's own LPS for a world point of the views.
  Vec3 toNode(const Vec3& world) const;
  Vec3 normalToNode(const Vec3& worldNormal) const;
  void showBrush(SliceView* view, const QPointF& pos);
  void showPolygon(SliceView* view);
  void hideOutline(SliceView* view);
  void recordDab(std::chrono::steady_clock::time_point start);
  bool brushTool() const { return tool_ == Tool::Paint || tool_ == Tool::Erase; }

  SegmentEditorLogic* logic_;
  Tool tool_ = Tool::None;
  PolygonRegion region_ = PolygonRegion::Inside;
  PolygonExtent extent_ = PolygonExtent::Slice;
  EditAction scissorsAction_ = EditAction::Erase;
  std::vector<ViewProps> views_;
  // Gesture state
  QPointer<SliceView> active_;
  QPointF pressPos_, lastPos_;
  bool moved_ = false;
  std::vector<Vec3> polygon_;     // world LPS
  std::vector<QPointF> polygonPx_;
  std::vector<double> dabTimes_;
};

} // namespace hepatica
