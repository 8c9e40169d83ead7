// Two 3D views (layouts dual3d / dual3dOnly) with their own cameras and
// per-view visibility; markups under a transform drawn at their transformed
// positions (3D and slice views) and stored in their own coordinates when
// dragged; dragging a control point over a surface in the 3D view.
#include <cmath>

#include <QTemporaryDir>
#include <QTest>
#include <gtest/gtest.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkRenderer.h>

#include "ViewTestUtils.h"
#include "io/SceneBundle.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"
#include "views/SliceView.h"
#include "views/ThreeDDisplayableManagers.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

TransformNode* addTranslation(Scene* scene, const Vec3& t) {
  auto* transform = scene->addNew<TransformNode>("shift");
  vtkNew<vtkMatrix4x4> m;
  for (int a = 0; a < 3; ++a) m->SetElement(a, 3, t[a]);
  transform->setMatrixToParent(m);
  return transform;
}

int countPixels(const QImage& img, bool (*test)(QRgb)) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) n += test(img.pixel(x, y));
  return n;
}
bool isRed(QRgb c) { return qRed(c) > 150 && qGreen(c) < 60 && qBlue(c) < 60; }
bool isGreen(QRgb c) { return qGreen(c) > 150 && qRed(c) < 60 && qBlue(c) < 60; }

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

} // namespace

TEST(TwoThreeDViews, LayoutsShowTwoRenderWindowsWithTheirOwnCamerasAndPerViewVisibility) {
  vtkNew<Scene> scene;
  ViewLayout layout;
  layout.resize(1000, 700);
  layout.show();
  layout.setScene(scene);
  QApplication::processEvents();
  EXPECT_EQ(layout.threeDViews().size(), 1u) << "the second 3D view is made on demand";

  ModelNode* red = addSphere(scene, {0, 0, 0}, 20, {1, 0, 0});
  ModelNode* green = addSphere(scene, {60, 0, 0}, 20, {0, 1, 0});
  red->displayNode()->setViewNames({"3d"});
  green->displayNode()->setViewNames({ViewLayout::kSecondThreeDViewName});

  scene->setLayout("dual3d");
  QApplication::processEvents();
  EXPECT_EQ(layout.layoutName(), "dual3d");
  ASSERT_EQ(layout.threeDViews().size(), 2u);
  ThreeDView* left = layout.threeDViews()[0];
  ThreeDView* right = layout.threeDViews()[1];
  EXPECT_EQ(right, layout.secondThreeDView());
  EXPECT_EQ(right->viewName(), "3d2");
  EXPECT_TRUE(left->isVisible() && right->isVisible());
  for (SliceView* v : layout.sliceViews()) EXPECT_TRUE(v->isVisible()) << v->viewName();
  EXPECT_NE(left->renderWindow(), right->renderWindow());
  EXPECT_NE(left->renderer()->GetActiveCamera(), right->renderer()->GetActiveCamera());
  EXPECT_NEAR(left->width(), right->width(), 4) << "side by side, same size";

  layout.resetViews();
  left->setCameraPreset(ThreeDView::CameraPreset::Anterior);
  right->setCameraPreset(ThreeDView::CameraPreset::Left);
  double pl[3], pr[3];
  left->renderer()->GetActiveCamera()->GetDirectionOfProjection(pl);
  right->renderer()->GetActiveCamera()->GetDirectionOfProjection(pr);
  EXPECT_NEAR(pl[1], 1, 1e-9) << "anterior: looking along +y";
  EXPECT_NEAR(pr[0], -1, 1e-9) << "left: looking along -x";
  // Rotating one camera leaves the other alone.
  left->renderer()->GetActiveCamera()->Azimuth(30);
  right->renderer()->GetActiveCamera()->GetDirectionOfProjection(pr);
  EXPECT_NEAR(pr[0], -1, 1e-9);

  const QImage a = grabAs(*left, "dual3d_left"), b = grabAs(*right, "dual3d_right");
  EXPECT_GT(countPixels(a, isRed), 500);
  EXPECT_EQ(countPixels(a, isGreen), 0) << "green is only visible in 3d2";
  EXPECT_GT(countPixels(b, isGreen), 500);
  EXPECT_EQ(countPixels(b, isRed), 0) << "red is only visible in 3d";

  scene->setLayout("dual3dOnly");
  QApplication::processEvents();
  EXPECT_TRUE(left->isVisible() && right->isVisible());
  for (SliceView* v : layout.sliceViews()) EXPECT_FALSE(v->isVisible());
  {
    // Scene state: a saved scene opens in the two-view layout with its per-view visibility.
    QTemporaryDir dir;
    const std::string path = dir.filePath("dual.hepatica").toStdString();
    io::saveScene(*scene, path);
    vtkNew<Scene> back;
    io::loadScene(*back, path);
    ViewLayout reopened;
    reopened.resize(800, 500);
    reopened.show();
    reopened.setScene(back);
    QApplication::processEvents();
    EXPECT_EQ(reopened.layoutName(), "dual3dOnly");
    ASSERT_EQ(reopened.threeDViews().size(), 2u);
    EXPECT_TRUE(reopened.threeDViews()[1]->isVisible());
    auto* g = ModelNode::SafeDownCast(back->nodeByID(green->id()));
    ASSERT_TRUE(g);
    EXPECT_TRUE(g->displayNode()->visibleIn("3d2"));
    EXPECT_FALSE(g->displayNode()->visibleIn("3d"));
  }
  scene->setLayout("3dOnly");
  EXPECT_FALSE(right->isVisible());
  EXPECT_TRUE(left->isVisible());

  // Placement works in the second view too, named after it.
  scene->setLayout("dual3dOnly");
  QApplication::processEvents();
  layout.setPlacementMode(true);
  right->resetCamera();
  grab(*right);
  Vec3 placed{0, 0, 0};
  QString from;
  QObject::connect(&layout, &ViewLayout::pointPlaced, [&](const Vec3& p, const QString& v) { placed = p, from = v; });
  QTest::mouseClick(right, Qt::LeftButton, Qt::NoModifier, QPoint(right->width() / 2, right->height() / 2));
  EXPECT_EQ(from, "3d2");
  EXPECT_NEAR(distance(placed, {60, 0, 0}), 20, 0.3) << "on the green sphere";
}

TEST(TransformedMarkups, DrawnAtTheTransformedPositionInThe3DView) {
  vtkNew<Scene> scene;
  ThreeDView view;
  view.resize(400, 400);
  view.show();
  view.setScene(scene);
  auto* markups = scene->addNew<MarkupsNode>("F");
  markups->ensureDisplayNode();
  markups->addPoint({1, 2, 3});
  markups->addPoint({-4, 5, 6});
  grab(view);
  auto centre = [&](vtkActor* a) {
    double b[6];
    a->GetBounds(b);
    return Vec3{(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  };
  vtkActor* glyphs = view.markupsManager()->glyphActor(markups);
  ASSERT_TRUE(glyphs);
  const Vec3 before = centre(glyphs);
  EXPECT_NEAR(before[0], -1.5, 1e-6);

  TransformNode* shift = addTranslation(scene, {30, -20, 10});
  markups->setReference(role::Transform, shift->id());
  grab(view);
  const Vec3 after = centre(glyphs);
  EXPECT_NEAR(after[0], before[0] + 30, 1e-6);
  EXPECT_NEAR(after[1], before[1] - 20, 1e-6);
  EXPECT_NEAR(after[2], before[2] + 10, 1e-6);
  EXPECT_NEAR(markups->point(0).position[0], 1, 0) << "the stored point is unchanged";
  // Changing the transform moves the drawing along.
  vtkNew<vtkMatrix4x4> m;
  m->SetElement(0, 3, -10);
  shift->setMatrixToParent(m);
  grab(view);
  EXPECT_NEAR(centre(glyphs)[0], before[0] - 10, 1e-6);
  EXPECT_NEAR(centre(glyphs)[1], before[1], 1e-6);
}

TEST(TransformedMarkups, SliceViewDrawsAndDragsThemInTheNodesCoordinates) {
  vtkNew<Scene> scene;
  SliceView view{SliceView::Orientation::Axial};
  view.resize(400, 400);
  view.show();
  view.setScene(scene);
  addPhantomCT(scene);
  auto* markups = scene->addNew<MarkupsNode>("F");
  markups->ensureDisplayNode();
  const Vec3 local{-10, 20, -6};
  markups->addPoint(local);
  const Vec3 t{15, -5, 6};
  markups->setReference(role::Transform, addTranslation(scene, t)->id());
  const Vec3 world{local[0] + t[0], local[1] + t[1], local[2] + t[2]};
  view.jumpTo(world);
  auto reddish = [&](const QImage& img, const QPointF& w) {
    int n = 0;
    for (int dy = -12; dy <= 12; ++dy)
      for (int dx = -12; dx <= 12; ++dx) {
        const QRgb c = img.pixel(int(w.x()) + dx, int(w.y()) + dy);
        n += qRed(c) > 180 && qGreen(c) < 160 && qBlue(c) < 160;
      }
    return n;
  };
  const QImage img = grabAs(view, "axial_transformed_markup");
  EXPECT_GT(reddish(img, view.lpsToWidget(world)), 5) << "drawn at the transformed position";
  EXPECT_EQ(reddish(img, view.lpsToWidget(local)), 0) << "not at the stored one";
  view.jumpTo(local); // the untransformed slice: nothing there
  EXPECT_EQ(reddish(grab(view), view.lpsToWidget(local)), 0);
  view.jumpTo(world);
  grab(view);

  // Dragging picks the drawn glyph and stores the new position in the node's coordinates.
  const QPointF w = view.lpsToWidget(world);
  sendMouse(&view, QEvent::MouseButtonPress, w, Qt::LeftButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseMove, w + QPointF(20, 0), Qt::NoButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseButtonRelease, w + QPointF(20, 0), Qt::LeftButton, Qt::NoButton);
  const Vec3 dropped = view.widgetToLPS(w + QPointF(20, 0));
  EXPECT_NEAR(markups->point(0).position[0], dropped[0] - t[0], 1e-6);
  EXPECT_NEAR(markups->point(0).position[1], dropped[1] - t[1], 1e-6);
  EXPECT_NEAR(markups->point(0).position[2], dropped[2] - t[2], 1e-6);
  EXPECT_GT(markups->point(0).position[0], local[0] + 1);
}

TEST(ThreeDPointDrag, ControlPointSlidesOverTheSurfaceAndOneUndoRestoresIt) {
  vtkNew<Scene> scene;
  ThreeDView view;
  view.resize(400, 400);
  view.show();
  view.setScene(scene);
  addSphere(scene, {0, 0, 0}, 30, {1, 0, 0});
  auto* markups = scene->addNew<MarkupsNode>("F");
  markups->ensureDisplayNode();
  const Vec3 start{0, -30, 0}; // the front of the sphere, facing the anterior camera
  markups->addPoint(start);
  view.setCameraPreset(ThreeDView::CameraPreset::Anterior);
  grab(view);
  const size_t steps = scene->undoStack().size();
  const QPointF from = view.worldToWidget(start);
  const QPointF to = from + QPointF(40, -25);
  sendMouse(&view, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseMove, from + QPointF(20, -10), Qt::NoButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
  const Vec3 moved = markups->point(0).position;
  EXPECT_NEAR(distance(moved, {0, 0, 0}), 30, 0.3) << "on the sphere's surface";
  EXPECT_GT(distance(moved, start), 10);
  const QPointF shown = view.worldToWidget(moved);
  EXPECT_NEAR(shown.x(), to.x(), 1.5);
  EXPECT_NEAR(shown.y(), to.y(), 1.5);
  double dir[3];
  view.renderer()->GetActiveCamera()->GetDirectionOfProjection(dir);
  EXPECT_NEAR(dir[1], 1, 1e-9) << "the drag did not rotate the camera";
  ASSERT_EQ(scene->undoStack().size(), steps + 1) << "one undo step per drag";
  scene->undoStack().undo();
  auto* restored = MarkupsNode::SafeDownCast(scene->nodeByID(markups->id()));
  ASSERT_TRUE(restored);
  EXPECT_NEAR(distance(restored->point(0).position, start), 0, 1e-9);
}
