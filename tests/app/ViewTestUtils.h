#pragma once
// Synthetic data and pixel helpers for the view tests.
#include <cmath>
#include <cstdlib>
#include <string>

#include <QApplication>
#include <QImage>
#include <QMouseEvent>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>

#include "scene/DisplayNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/VolumeNode.h"
#include "views/VtkOpenGLWidget.h"

namespace hepatica::test {

// CT phantom: −1000 HU air, a 100 HU box, a 300 HU sphere of radius 8 mm.
struct Phantom {
  static constexpr int nx = 64, ny = 64, nz = 40;
  ImageGeometry geometry() const {
    ImageGeometry g;
    g.origin = {-32, -40, -20};
    g.spacing = {1.0, 1.25, 2.0};
    return g;
  }
  Vec3 sphereCentre() const { return {0, 0, 0}; }
  double sphereRadius = 8;
  // Box: x in [-20, 20], y in [-25, 25], z in [-15, 15].
  bool inBox(const Vec3& p) const { return std::abs(p[0]) <= 20 && std::abs(p[1]) <= 25 && std::abs(p[2]) <= 15; }
};

inline VolumeNode* addPhantomCT(Scene* scene, const Phantom& ph = {}) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(Phantom::nx, Phantom::ny, Phantom::nz);
  img->AllocateScalars(VTK_SHORT, 1);
  const ImageGeometry g = ph.geometry();
  auto* p = static_cast<short*>(img->GetScalarPointer());
  for (int k = 0; k < Phantom::nz; ++k)
    for (int j = 0; j < Phantom::ny; ++j)
      for (int i = 0; i < Phantom::nx; ++i) {
        const Vec3 x = g.indexToPhysical({double(i), double(j), double(k)});
        const Vec3 c = ph.sphereCentre();
        const double r = std::sqrt((x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
                                   (x[2] - c[2]) * (x[2] - c[2]));
        *p++ = r <= ph.sphereRadius ? 300 : ph.inBox(x) ? 100 : -1000;
      }
  auto volume = vtkSmartPointer<VolumeNode>::New();
  volume->setName("CT");
  volume->setImageData(img, g);
  scene->addNode(volume);
  auto* d = VolumeDisplayNode::SafeDownCast(volume->ensureDisplayNode());
  d->setWindowLevel(400, 40);
  return volume;
}

/// An unsigned char mask on the grid `dims`: 1 where inside(i, j, k).
template <class Inside>
vtkSmartPointer<vtkImageData> maskWhere(const int dims[3], Inside inside) {
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->SetDimensions(dims);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) *m++ = inside(i, j, k) ? 1 : 0;
  return mask;
}

/// A sphere model (48 x 48 facets) of radius r mm at c, shown in `color`.
inline ModelNode* addSphere(Scene* scene, const Vec3& c, double r, const Color& color) {
  vtkNew<vtkSphereSource> src;
  src->SetCenter(c[0], c[1], c[2]);
  src->SetRadius(r);
  src->SetThetaResolution(48);
  src->SetPhiResolution(48);
  src->Update();
  auto* model = scene->addNew<ModelNode>("sphere");
  model->setPolyData(src->GetOutput());
  model->ensureDisplayNode()->setColor(color);
  return model;
}

/// Shows the widget and returns its rendered frame.
inline QImage grab(VtkOpenGLWidget& w) {
  if (!w.isVisible()) w.show();
  QApplication::processEvents();
  w.requestRender();
  QImage img = w.grabFramebuffer();
  if (const char* dir = std::getenv("HEPATICA_SAVE_IMAGES"))
    img.save(QString("%1/%2.png").arg(dir, w.objectName()));
  return img;
}

inline QImage grabAs(VtkOpenGLWidget& w, const QString& name) {
  const QString old = w.objectName();
  w.setObjectName(name);
  QImage img = grab(w);
  w.setObjectName(old);
  return img;
}

/// Expected 8-bit grey of a value under window/level.
inline double greyOf(double value, double window, double level) {
  const double g = (value - (level - window / 2)) / window * 255;
  return std::clamp(g, 0.0, 255.0);
}

inline void sendMouse(QWidget* w, QEvent::Type type, const QPointF& pos, Qt::MouseButton button,
                      Qt::MouseButtons buttons, Qt::KeyboardModifiers mods = Qt::NoModifier) {
  QMouseEvent ev(type, pos, w->mapToGlobal(pos), button, buttons, mods);
  QApplication::sendEvent(w, &ev);
}

/// A left-button drag from `from` to `to` (one move to the midpoint, one to
/// `to`), then the pending events processed.
inline void drag(QWidget* w, const QPointF& from, const QPointF& to) {
  sendMouse(w, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
  for (const QPointF& at : {(from + to) / 2, to}) sendMouse(w, QEvent::MouseMove, at, Qt::NoButton, Qt::LeftButton);
  sendMouse(w, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
  QCoreApplication::processEvents();
}

} // namespace hepatica::test
