#pragma once
// The 3D view: models, segment surfaces, markups and (optionally) the slice
// views' planes, in LPS world coordinates. Rotation/zoom/pan come from VTK's
// trackball-camera style; in placement mode a left click picks a surface
// point and emits pointPlaced(lps, viewName). A left-drag that starts on a
// markup control point moves it over the surfaces under the mouse (one undo
// step per drag). Several 3D views (e.g. "3d" and "3d2") each have their own
// camera and show what the display nodes make visible in their name.
#include <memory>
#include <string>
#include <vector>

#include <QPointF>
#include <QPointer>
#include <QString>

#include "scene/ImageGeometry.h"
#include "views/PointMover.h"
#include "views/SliceCursor.h"
#include "views/VtkOpenGLWidget.h"

class vtkImageSlice;

namespace hepatica {

class DisplayableManagerGroup;
class Scene;
class SliceView;

class ThreeDView : public VtkOpenGLWidget {
  Q_OBJECT
public:
  enum class CameraPreset { Anterior, Posterior, Left, Right, Superior, Inferior };

  explicit ThreeDView(QWidget* parent = nullptr);
  /// A 3D view with another name than "3d" (display nodes' view names).
  explicit ThreeDView(const std::string& viewName, QWidget* parent = nullptr);
  ~ThreeDView() override;

  void setScene(Scene* scene);
  Scene* scene() const;
  /// "3d" (or the name given): the name display nodes use.
  const std::string& viewName() const { return viewName_; }

  /// Fits the camera to everything visible, keeping the view direction.
  void resetCamera();
  /// Looks at the scene from the patient's anterior, left, ... side.
  void setCameraPreset(CameraPreset preset);

  void setPlacementMode(bool on) { placementMode_ = on; }
  bool placementMode() const { return placementMode_; }
  /// Surface point (models, segment surfaces) under a widget position.
  bool pickSurface(const QPointF& pos, Vec3& lps);
  /// Widget position (logical px) where a world point is drawn.
  QPointF worldToWidget(const Vec3& lps) const;

  /// How dragged control points follow the mouse (see PointMover.h).
  void setPointMover(PointMover mover) { mover_ = std::move(mover); }
  /// The markups manager (tests read displayed positions from it).
  class MarkupsDisplayableManager* markupsManager() const { return markups_; }

  /// Blocks until segment surfaces being meshed in the background are shown (tests).
  void waitForSegmentSurfaces();

  /// Shows a slice view's resliced background as a textured plane.
  void addSliceView(SliceView* view);
  void setSlicePlanesVisible(bool on);
  bool slicePlanesVisible() const { return slicePlanesVisible_; }

signals:
  void pointPlaced(const hepatica::Vec3& lps, const QString& viewName);

protected:
  void prepareRender() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;

private:
  struct SlicePlane {
    QPointer<SliceView> view;
    vtkSmartPointer<vtkImageSlice> actor;
  };
  void bindSlicePlane(SlicePlane& plane);
  void noteCameraFramed();

  bool beginPointDrag(const QPointF& pos);
  void dragPointTo(const QPointF& pos);

  std::string viewName_ = "3d";
  std::unique_ptr<DisplayableManagerGroup> managers_;
  class SegmentationSurfaceDisplayableManager* segmentSurfaces_ = nullptr;
  class MarkupsDisplayableManager* markups_ = nullptr;
  PointMover mover_;
  class MarkupsNode* dragNode_ = nullptr;
  int dragPoint_ = -1;
  std::vector<SlicePlane> planes_;
  bool slicePlanesVisible_ = false;
  bool placementMode_ = false;
  bool placing_ = false;
  QPointF pressPos_;
  bool cameraInitialized_ = false;
};

} // namespace hepatica
