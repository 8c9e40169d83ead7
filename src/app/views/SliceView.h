#pragma once
// A 2D slice view (axial, sagittal or coronal) in physical space.
//
// The renderer's world is the slice plane: world (x, y) = (u, v) mm along
// the screen-right and screen-up axes, so LPS = U·u + V·v + offset·A, where
// A is the scroll axis. Each volume/segmentation layer is resliced through
// ResliceAxes = inverse(IJK→world) · sliceToLPS, so oblique volumes need no
// special case. Radiological convention:
//   axial:    right = patient left (+x), up = anterior (−y), scroll = +z
//   coronal:  right = +x,               up = superior (+z), scroll = +y
//   sagittal: right = posterior (+y),   up = superior (+z), scroll = +x
// Mouse: wheel / Up / Down / PageUp / PageDown scroll; left-drag window
// (horizontal) and level (vertical); left-click sets the linked cursor;
// shift-move moves the cursor; right-drag zooms; middle-drag pans; left-drag
// on a markup control point moves it (undoable). In placement mode a left
// click emits pointPlaced() instead.
#include <array>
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

class vtkActor;
class vtkAlgorithmOutput;
class vtkCornerAnnotation;
class vtkImageProperty;
class vtkMatrix4x4;
class vtkPolyData;

namespace hepatica {

class DisplayableManagerGroup;
class MarkupsNode;
class Scene;
class VolumeNode;

struct WindowLevelPreset {
  std::string name;
  double window;
  double level;
};

class SliceView : public VtkOpenGLWidget {
  Q_OBJECT
public:
  enum class Orientation { Axial, Sagittal, Coronal };

  explicit SliceView(Orientation orientation, QWidget* parent = nullptr);
  ~SliceView() override;

  /// CT presets: abdomen 400/40, liver 150/90, bone 1800/400, lung 1500/−600.
  static const std::vector<WindowLevelPreset>& windowLevelPresets();
  static std::string orientationName(Orientation o);

  void setScene(Scene* scene);
  Scene* scene() const;
  void setSliceCursor(SliceCursor* cursor);
  SliceCursor* sliceCursor() const { return cursor_; }

  Orientation orientation() const { return orientation_; }
  /// "axial", "sagittal" or "coronal": the name display nodes use.
  const std::string& viewName() const { return viewName_; }

  // --- slice geometry -----------------------------------------------------
  const Vec3& axisU() const { return u_; }     ///< screen right, LPS
  const Vec3& axisV() const { return v_; }     ///< screen up, LPS
  const Vec3& scrollAxis() const { return a_; } ///< +z, +x or +y
  /// Slice → LPS (columns U, V, U×V, origin); the view owns and updates it.
  vtkMatrix4x4* sliceToLPS() const;
  /// Slice position along the scroll axis (LPS mm).
  double sliceOffset() const { return offset_; }
  void setSliceOffset(double mm);
  /// Scroll step: the background volume's spacing along the normal (1 mm without).
  double sliceSpacing() const;
  /// Moves by n slices, snapping to the background volume's voxel centres.
  void scrollSlices(int n);
  /// Slice index in the background volume and the number of slices.
  int sliceIndex() const;
  int sliceCount() const;
  /// Moves the slice so that the plane contains `lps`.
  void jumpTo(const Vec3& lps);
  /// Centres the slice and zooms to fit the background volume.
  void fitToVolume();

  // --- coordinates ----------------------------------------------------------
  /// Physical point on the slice plane under a widget position (logical px).
  Vec3 widgetToLPS(const QPointF& pos) const;
  /// Widget position (logical px) of a physical point projected on the plane.
  QPointF lpsToWidget(const Vec3& lps) const;

  // --- content ----------------------------------------------------------------
  /// The bottom layer: an explicitly chosen volume, else the first visible one.
  VolumeNode* backgroundVolume() const;
  void setBackgroundVolumeID(const std::string& id);
  /// Resliced background image (for textured planes in the 3D view) and its
  /// display property; null without a background volume.
  vtkAlgorithmOutput* backgroundOutputPort() const;
  vtkImageProperty* backgroundProperty() const;

  void setPlacementMode(bool on) { placementMode_ = on; }
  bool placementMode() const { return placementMode_; }
  /// How dragged control points follow the mouse (see PointMover.h).
  void setPointMover(PointMover mover) { mover_ = std::move(mover); }
  void setCrosshairVisible(bool on);
  bool crosshairVisible() const { return crosshairVisible_; }

  /// Text shown in the corner annotation (for tests and status bars).
  QString annotationText() const;

signals:
  void pointPlaced(const hepatica::Vec3& lps, const QString& viewName);
  void sliceChanged(double offset);
  void backgroundChanged();

protected:
  void prepareRender() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void resizeGL(int w, int h) override;

private:
  friend class SliceVolumeDisplayableManager;
  void updateSliceMatrix();
  void onBackgroundMaybeChanged();
  void updateCrosshair();
  void updateAnnotation();
  void onCursorChanged(const Vec3& lps, const QString& source);
  void applyWindowLevelDrag(const QPointF& pos);
  bool beginPointDrag(const QPointF& pos);
  void zoomDrag(const QPointF& pos);
  void panDrag(const QPointF& pos);
  void fitCamera();
  /// Slice-plane world coordinates (u, v) under a widget position.
  std::array<double, 2> widgetToWorld(const QPointF& pos) const;

  Orientation orientation_;
  std::string viewName_;
  Vec3 u_, v_, a_;
  double offset_ = 0;
  vtkSmartPointer<vtkMatrix4x4> sliceToLPS_;
  std::unique_ptr<DisplayableManagerGroup> managers_;
  class SliceVolumeDisplayableManager* volumes_ = nullptr;
  class SliceMarkupsDisplayableManager* markups_ = nullptr;
  QPointer<SliceCursor> cursor_;
  std::string backgroundID_;
  std::string lastBackgroundID_;

  vtkSmartPointer<vtkActor> crosshair_;
  vtkSmartPointer<vtkPolyData> crosshairLines_;
  vtkSmartPointer<vtkCornerAnnotation> annotation_;
  bool crosshairVisible_ = true;
  bool placementMode_ = false;

  // Mouse interaction state.
  enum class Drag { None, WindowLevel, Zoom, Pan, Point };
  Drag drag_ = Drag::None;
  QPointF pressPos_, lastPos_;
  bool moved_ = false;
  double startWindow_ = 0, startLevel_ = 0, startScale_ = 1;
  MarkupsNode* dragNode_ = nullptr;
  int dragPoint_ = -1;
  PointMover mover_;
  double wheelAccumulator_ = 0;
  bool userMovedCamera_ = false;
};

} // namespace hepatica
