#pragma once
// The view area: three slice views and the 3D view arranged in one of the
// layouts. The layout is scene state (Scene::layout(), saved with the
// scene); the widget follows Scene::LayoutChangedEvent.
#include <string>
#include <vector>

#include <QStringList>
#include <QWidget>
#include <vtkSmartPointer.h>

#include "scene/Scene.h"
#include "scene/ViewNames.h"

#include "scene/ImageGeometry.h"
#include "views/PointMover.h"
#include "views/SliceCursor.h"

class QGridLayout;
class vtkObject;

namespace hepatica {

class Scene;
class SliceView;
class ThreeDView;

class ViewLayout : public QWidget {
  Q_OBJECT
public:
  explicit ViewLayout(QWidget* parent = nullptr);
  /// Convenience: a layout showing `scene`.
  explicit ViewLayout(Scene* scene, QWidget* parent = nullptr);
  ~ViewLayout() override;

  /// "conventional" (3D above three slices), "fourUp" (2×2), "3dOnly",
  /// "singleSlice" (axial), "axial", "sagittal", "coronal", "dual3d" (two
  /// 3D views side by side above the three slices), "dual3dOnly".
  static const QStringList& layoutNames();

  void setScene(Scene* scene);
  Scene* scene() const { return scene_; }

  /// Sets the scene's layout (or applies it directly without a scene).
  void setLayoutName(const QString& name);
  QString layoutName() const { return current_; }

  /// "axial", "sagittal" or "coronal"; nullptr otherwise.
  SliceView* sliceView(const QString& name) const;
  std::vector<SliceView*> sliceViews() const;
  ThreeDView* threeDView() const { return threeD_; }
  /// The second 3D view ("3d2", own camera), created by the first dual
  /// layout (or by this call); display nodes choose what it shows.
  ThreeDView* secondThreeDView();
  /// The 3D views that exist: "3d", then "3d2" once created.
  std::vector<ThreeDView*> threeDViews() const;
  /// Name display nodes use for the second 3D view.
  static constexpr const char* kSecondThreeDViewName = viewname::SecondThreeD;
  SliceCursor* cursor() const { return cursor_; }

  void setPlacementMode(bool on);
  /// How dragged control points follow the mouse in every view (PointMover.h).
  /// Movers are asked in the order added until one places the point.
  void addPointMover(PointMover mover);
  /// Fits the slice views to the background volume and the 3D camera to the content.
  void resetViews();

signals:
  void pointPlaced(const hepatica::Vec3& lps, const QString& viewName);
  void layoutChanged(const QString& name);

private:
  void applyLayout(const QString& name);
  void setUpThreeDView(ThreeDView* view);
  void onLayoutEvent(vtkObject*, unsigned long, void*);

  QGridLayout* grid_;
  SliceView* axial_;
  SliceView* sagittal_;
  SliceView* coronal_;
  ThreeDView* threeD_;
  ThreeDView* threeD2_ = nullptr;
  SliceCursor* cursor_;
  bool placementMode_ = false;
  std::vector<PointMover> movers_;
  PointMover mover_; // asks movers_ in turn
  vtkSmartPointer<Scene> scene_;
  unsigned long layoutTag_ = 0;
  QString current_;
};

} // namespace hepatica
