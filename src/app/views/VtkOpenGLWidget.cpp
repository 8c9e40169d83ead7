// GL constants come from Qt's GL headers; no VTK header used here pulls in
// GLEW (which must not follow Qt's gl.h).
#include "views/VtkOpenGLWidget.h"

#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

#include <QApplication>
#include <QCursor>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QSurfaceFormat>
#include <QTimer>
#include <QWheelEvent>
#include <QScreen>

namespace hepatica {

void VtkOpenGLWidget::setupDefaultSurfaceFormat() {
  // Debian's VTK loads GL through GLEW/GLX; an EGL context (wayland, or
  // Qt's EGL-on-xcb) makes GLEW fail, so force the GLX-based xcb platform.
  qputenv("QT_QPA_PLATFORM", "xcb");
  qputenv("QT_XCB_GL_INTEGRATION", "xcb_glx");
  QSurfaceFormat fmt;
  fmt.setRenderableType(QSurfaceFormat::OpenGL);
  fmt.setVersion(3, 2);
  fmt.setProfile(QSurfaceFormat::CoreProfile);
  fmt.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  fmt.setRedBufferSize(8);
  fmt.setGreenBufferSize(8);
  fmt.setBlueBufferSize(8);
  fmt.setAlphaBufferSize(8);
  fmt.setDepthBufferSize(24);
  fmt.setStencilBufferSize(0);
  fmt.setSamples(0);
  QSurfaceFormat::setDefaultFormat(fmt);
  QCoreApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
}

VtkOpenGLWidget::VtkOpenGLWidget(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  setMinimumSize(64, 64);

  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  // Until initializeGL() there is no context: VTK must not try to render.
  window_->SetReadyForRendering(false);
  window_->SetFrameBlitModeToNoBlit();
  window_->SetMultiSamples(0);
  window_->SetUseOffScreenBuffers(false);
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &VtkOpenGLWidget::onMakeCurrent);
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &VtkOpenGLWidget::onIsCurrent);
  window_->AddObserver(vtkCommand::WindowFrameEvent, this, &VtkOpenGLWidget::onFrame);
  window_->AddObserver(vtkCommand::CursorChangedEvent, this, &VtkOpenGLWidget::onCursorChanged);

  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  window_->AddRenderer(renderer_);

  interactor_ = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  interactor_->SetRenderWindow(window_);
  // Styles call Render() on the interactor; redirect that to a deferred
  // repaint so VTK only ever renders inside paintGL().
  interactor_->EnableRenderOff();
  interactor_->TimerEventResetsTimerOff();
  interactor_->AddObserver(vtkCommand::RenderEvent, this, &VtkOpenGLWidget::onInteractorRender);
  interactor_->AddObserver(vtkCommand::CreateTimerEvent, this, &VtkOpenGLWidget::onCreateTimer);
  interactor_->AddObserver(vtkCommand::DestroyTimerEvent, this, &VtkOpenGLWidget::onDestroyTimer);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor_->SetInteractorStyle(style);
  interactor_->Initialize();
}

VtkOpenGLWidget::~VtkOpenGLWidget() {
  for (auto& [id, timer] : timers_) delete timer;
  timers_.clear();
  // Release GL resources while the context still exists.
  makeCurrent();
  cleanupContext();
  doneCurrent();
  window_->RemoveAllObservers();
  interactor_->RemoveAllObservers();
}

vtkGenericOpenGLRenderWindow* VtkOpenGLWidget::renderWindow() const { return window_; }
vtkGenericRenderWindowInteractor* VtkOpenGLWidget::interactor() const { return interactor_; }
vtkRenderer* VtkOpenGLWidget::renderer() const { return renderer_; }

void VtkOpenGLWidget::requestRender() {
  needsRender_ = true;
  update();
}

void VtkOpenGLWidget::renderNow() {
  // Render into the widget's framebuffer right away (allowed after
  // makeCurrent()); Qt composes it on the next paint.
  needsRender_ = true;
  if (!glInitialized_ || !isVisible()) return;
  makeCurrent();
  paintGL();
  doneCurrent();
  update();
}

void VtkOpenGLWidget::cleanupContext() {
  // Called from aboutToBeDestroyed and the destructor; disconnect first so
  // the slot never runs on a half-destroyed widget.
  if (context()) disconnect(context(), &QOpenGLContext::aboutToBeDestroyed, this, nullptr);
  if (glInitialized_) {
    window_->Finalize();
    window_->SetReadyForRendering(false);
    glInitialized_ = false;
  }
}

void VtkOpenGLWidget::initializeGL() {
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
    makeCurrent();
    cleanupContext();
    doneCurrent();
  }, Qt::DirectConnection);
  auto* state = window_->GetState();
  state->Reset();
  state->vtkglDepthFunc(GL_LEQUAL); // Qt leaves GL_LESS, VTK expects GL_LEQUAL
  window_->SetForceMaximumHardwareLineWidth(1);
  window_->SetReadyForRendering(true);
  window_->SetOwnContext(0);
  window_->OpenGLInitContext();
  glInitialized_ = true;
  needsRender_ = true;
}

void VtkOpenGLWidget::resizeGL(int w, int h) {
  const double dpr = devicePixelRatioF();
  const int dw = static_cast<int>(w * dpr + 0.5), dh = static_cast<int>(h * dpr + 0.5);
  interactor_->UpdateSize(dw, dh);
  window_->SetSize(dw, dh);
  if (auto* s = screen()) {
    const QSize ss = s->size() * dpr;
    window_->SetScreenSize(ss.width(), ss.height());
  }
  window_->SetDPI(static_cast<int>(72 * dpr));
  needsRender_ = true;
}

void VtkOpenGLWidget::paintGL() {
  if (!glInitialized_) return;
  inPaint_ = true;
  auto* state = window_->GetState();
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);
  if (needsRender_) {
    needsRender_ = false;
    prepareRender();
    window_->Render();
    ++renderCount_;
  }
  // A render may have switched contexts (other widgets updating).
  makeCurrent();
  QOpenGLExtraFunctions* f = context()->extraFunctions();
  const QSize size = this->size() * devicePixelRatioF();
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  const GLenum bufs[1] = {GL_COLOR_ATTACHMENT0};
  f->glDrawBuffers(1, bufs);
  state->vtkglDisable(GL_SCISSOR_TEST);
  f->glDisable(GL_SCISSOR_TEST);
  int* last = window_->GetRenderFramebuffer()->GetLastSize();
  window_->BlitDisplayFramebuffer(0, 0, 0, last[0], last[1], 0, 0, size.width(), size.height(),
                                  GL_COLOR_BUFFER_BIT, GL_LINEAR);
  // VTK leaves alpha at 0; the composed widget would turn transparent.
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0, 0, 0, 1);
  f->glViewport(0, 0, size.width(), size.height());
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->Pop();
  inPaint_ = false;
  emit rendered();
}

// --- render window observers ------------------------------------------------

void VtkOpenGLWidget::onMakeCurrent(vtkObject*, unsigned long, void*) {
  // Not QOpenGLWidget::makeCurrent(): that rebinds Qt's framebuffer behind
  // VTK's state cache and VTK then renders into the wrong framebuffer.
  if (context()) context()->makeCurrent(context()->surface());
}

void VtkOpenGLWidget::onIsCurrent(vtkObject*, unsigned long, void* callData) {
  *static_cast<bool*>(callData) = context() && QOpenGLContext::currentContext() == context();
}

void VtkOpenGLWidget::onFrame(vtkObject*, unsigned long, void*) {
  // VTK rendered outside paintGL (e.g. a picker or exporter): show it.
  if (!inPaint_) update();
}

void VtkOpenGLWidget::onCursorChanged(vtkObject*, unsigned long, void* callData) {
  switch (*static_cast<int*>(callData)) {
    case VTK_CURSOR_CROSSHAIR: setCursor(Qt::CrossCursor); break;
    case VTK_CURSOR_SIZEALL: setCursor(Qt::SizeAllCursor); break;
    case VTK_CURSOR_HAND: setCursor(Qt::PointingHandCursor); break;
    default: unsetCursor(); break;
  }
}

void VtkOpenGLWidget::onInteractorRender(vtkObject*, unsigned long, void*) { requestRender(); }

void VtkOpenGLWidget::onCreateTimer(vtkObject*, unsigned long, void*) {
  const int id = interactor_->GetTimerEventId();
  auto* timer = new QTimer(this);
  timer->setSingleShot(interactor_->GetTimerEventType() == vtkRenderWindowInteractor::OneShotTimer);
  timer->setInterval(static_cast<int>(interactor_->GetTimerEventDuration()));
  connect(timer, &QTimer::timeout, this, [this, id] {
    interactor_->SetTimerEventId(id);
    interactor_->SetTimerEventPlatformId(id);
    interactor_->TimerEvent();
  });
  timers_[id] = timer;
  interactor_->SetTimerEventPlatformId(id);
  timer->start();
}

void VtkOpenGLWidget::onDestroyTimer(vtkObject*, unsigned long, void*) {
  auto it = timers_.find(interactor_->GetTimerEventPlatformId());
  if (it == timers_.end()) return;
  it->second->stop();
  it->second->deleteLater();
  timers_.erase(it);
}

// --- event forwarding -----------------------------------------------------

void VtkOpenGLWidget::setEventPosition(const QPointF& pos, Qt::KeyboardModifiers mods, int repeat) {
  const double dpr = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(static_cast<int>(pos.x() * dpr), static_cast<int>(pos.y() * dpr),
                                        (mods & Qt::ControlModifier) ? 1 : 0,
                                        (mods & Qt::ShiftModifier) ? 1 : 0, 0, repeat);
  interactor_->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
}

void VtkOpenGLWidget::forwardMouse(QMouseEvent* e) {
  const bool dbl = e->type() == QEvent::MouseButtonDblClick;
  setEventPosition(e->position(), e->modifiers(), dbl ? 1 : 0);
  unsigned long ev = vtkCommand::NoEvent;
  const bool press = e->type() == QEvent::MouseButtonPress || dbl;
  if (e->type() == QEvent::MouseMove) {
    ev = vtkCommand::MouseMoveEvent;
  } else if (press || e->type() == QEvent::MouseButtonRelease) {
    switch (e->button()) {
      case Qt::LeftButton: ev = press ? vtkCommand::LeftButtonPressEvent : vtkCommand::LeftButtonReleaseEvent; break;
      case Qt::RightButton: ev = press ? vtkCommand::RightButtonPressEvent : vtkCommand::RightButtonReleaseEvent; break;
      case Qt::MiddleButton: ev = press ? vtkCommand::MiddleButtonPressEvent : vtkCommand::MiddleButtonReleaseEvent; break;
      default: break;
    }
  }
  if (ev != vtkCommand::NoEvent) interactor_->InvokeEvent(ev, e);
}

void VtkOpenGLWidget::forwardWheel(QWheelEvent* e) {
  // Accumulate high-resolution deltas into standard 120-unit steps.
  wheelAccumulator_ += e->angleDelta().y();
  setEventPosition(e->position(), e->modifiers());
  while (wheelAccumulator_ >= 120) {
    wheelAccumulator_ -= 120;
    interactor_->InvokeEvent(vtkCommand::MouseWheelForwardEvent, e);
  }
  while (wheelAccumulator_ <= -120) {
    wheelAccumulator_ += 120;
    interactor_->InvokeEvent(vtkCommand::MouseWheelBackwardEvent, e);
  }
}

static const char* keySym(int key) {
  switch (key) {
    case Qt::Key_Up: return "Up";
    case Qt::Key_Down: return "Down";
    case Qt::Key_Left: return "Left";
    case Qt::Key_Right: return "Right";
    case Qt::Key_PageUp: return "Prior";
    case Qt::Key_PageDown: return "Next";
    case Qt::Key_Home: return "Home";
    case Qt::Key_End: return "End";
    case Qt::Key_Escape: return "Escape";
    case Qt::Key_Return: return "Return";
    case Qt::Key_Enter: return "KP_Enter";
    case Qt::Key_Delete: return "Delete";
    case Qt::Key_Backspace: return "BackSpace";
    case Qt::Key_Space: return "space";
    case Qt::Key_Shift: return "Shift_L";
    case Qt::Key_Control: return "Control_L";
    default: return nullptr;
  }
}

void VtkOpenGLWidget::forwardKey(QKeyEvent* e) {
  const QByteArray text = e->text().toLatin1();
  const char ascii = text.isEmpty() ? 0 : text[0];
  const char* sym = keySym(e->key());
  const QByteArray symText = sym ? QByteArray(sym) : text;
  const auto mods = e->modifiers();
  interactor_->SetKeyEventInformation((mods & Qt::ControlModifier) ? 1 : 0,
                                      (mods & Qt::ShiftModifier) ? 1 : 0, ascii,
                                      e->isAutoRepeat() ? e->count() : 0, symText.constData());
  interactor_->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
  if (e->type() == QEvent::KeyPress) {
    interactor_->InvokeEvent(vtkCommand::KeyPressEvent, e);
    if (ascii) interactor_->InvokeEvent(vtkCommand::CharEvent, e);
  } else {
    interactor_->InvokeEvent(vtkCommand::KeyReleaseEvent, e);
  }
}

void VtkOpenGLWidget::mousePressEvent(QMouseEvent* e) { if (forwardEvents_) forwardMouse(e); }
void VtkOpenGLWidget::mouseReleaseEvent(QMouseEvent* e) { if (forwardEvents_) forwardMouse(e); }
void VtkOpenGLWidget::mouseMoveEvent(QMouseEvent* e) { if (forwardEvents_) forwardMouse(e); }
void VtkOpenGLWidget::mouseDoubleClickEvent(QMouseEvent* e) { if (forwardEvents_) forwardMouse(e); }
void VtkOpenGLWidget::wheelEvent(QWheelEvent* e) { if (forwardEvents_) forwardWheel(e); }
void VtkOpenGLWidget::keyPressEvent(QKeyEvent* e) { if (forwardEvents_) forwardKey(e); }
void VtkOpenGLWidget::keyReleaseEvent(QKeyEvent* e) { if (forwardEvents_) forwardKey(e); }

void VtkOpenGLWidget::enterEvent(QEnterEvent* e) {
  if (!forwardEvents_) return;
  setEventPosition(e->position(), e->modifiers());
  interactor_->InvokeEvent(vtkCommand::EnterEvent, e);
}

void VtkOpenGLWidget::leaveEvent(QEvent* e) {
  if (forwardEvents_) interactor_->InvokeEvent(vtkCommand::LeaveEvent, e);
}

} // namespace hepatica
