#pragma once
// A QOpenGLWidget hosting a vtkGenericOpenGLRenderWindow (VTK 9.1 without
// its Qt module, whose Debian build is Qt5). VTK renders into its own
// framebuffers; paintGL() renders when needed and blits VTK's display
// framebuffer into the widget's. See docs/views.md and notes/stack.md.
#include <map>

#include <QOpenGLWidget>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

class QTimer;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkObject;
class vtkRenderer;

namespace hepatica {

class VtkOpenGLWidget : public QOpenGLWidget {
  Q_OBJECT
public:
  explicit VtkOpenGLWidget(QWidget* parent = nullptr);
  ~VtkOpenGLWidget() override;

  /// Call before constructing QApplication: OpenGL 3.2 core surface format,
  /// shared contexts and the xcb (GLX) platform that Debian's VTK needs.
  static void setupDefaultSurfaceFormat();

  vtkGenericOpenGLRenderWindow* renderWindow() const;
  vtkGenericRenderWindowInteractor* interactor() const;
  /// The renderer created with the widget (layer 0).
  vtkRenderer* renderer() const;

  /// Marks the view dirty and schedules a repaint; renders happen only in
  /// paintGL() so that many changes in one event-loop turn cost one frame.
  void requestRender();
  bool needsRender() const { return needsRender_; }
  /// Renders synchronously into the widget's framebuffer (tests, benchmarks).
  void renderNow();
  /// Number of VTK renders done so far (tests, benchmarks).
  int renderCount() const { return renderCount_; }

  /// Whether Qt input events are passed to the VTK interactor (and its style).
  void setForwardEventsToVtk(bool on) { forwardEvents_ = on; }

signals:
  void rendered();

protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;

  /// Hook run right before VTK renders: subclasses update lazily here.
  virtual void prepareRender() {}

  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;
  void enterEvent(QEnterEvent* e) override;
  void leaveEvent(QEvent* e) override;

  // Forwarders, so subclasses can pass events on selectively.
  void forwardMouse(QMouseEvent* e);
  void forwardWheel(QWheelEvent* e);
  void forwardKey(QKeyEvent* e);

private:
  void onMakeCurrent(vtkObject*, unsigned long, void*);
  void onIsCurrent(vtkObject*, unsigned long, void* callData);
  void onFrame(vtkObject*, unsigned long, void*);
  void onCursorChanged(vtkObject*, unsigned long, void* callData);
  void onInteractorRender(vtkObject*, unsigned long, void*);
  void onCreateTimer(vtkObject*, unsigned long, void*);
  void onDestroyTimer(vtkObject*, unsigned long, void*);
  void cleanupContext();
  void setEventPosition(const QPointF& pos, Qt::KeyboardModifiers mods, int repeat = 0);

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  std::map<int, QTimer*> timers_;
  bool needsRender_ = true;
  bool inPaint_ = false;
  bool glInitialized_ = false;
  bool forwardEvents_ = true;
  int renderCount_ = 0;
  double wheelAccumulator_ = 0;
};

} // namespace hepatica
