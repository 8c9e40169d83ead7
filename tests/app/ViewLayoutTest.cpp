// Layouts follow the scene's layout; the linked views and placement.
#include <QSignalSpy>
#include <gtest/gtest.h>
#include <vtkRenderer.h>

#include "ViewTestUtils.h"
#include "views/SliceView.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"

using namespace hepatica;
using namespace hepatica::test;

TEST(ViewLayout, FollowsSceneLayout) {
  vtkNew<Scene> scene;
  ViewLayout layout;
  layout.resize(900, 700);
  layout.show();
  layout.setScene(scene);
  QApplication::processEvents();
  EXPECT_EQ(layout.layoutName(), "conventional");
  EXPECT_TRUE(layout.threeDView()->isVisible());
  EXPECT_TRUE(layout.sliceView("coronal")->isVisible());

  scene->setLayout("3dOnly");
  EXPECT_EQ(layout.layoutName(), "3dOnly");
  EXPECT_TRUE(layout.threeDView()->isVisible());
  EXPECT_FALSE(layout.sliceView("axial")->isVisible());

  layout.setLayoutName("singleSlice");
  EXPECT_EQ(scene->layout(), "singleSlice");
  EXPECT_TRUE(layout.sliceView("axial")->isVisible());
  EXPECT_FALSE(layout.threeDView()->isVisible());

  scene->setLayout("fourUp");
  for (const char* n : {"axial", "sagittal", "coronal"}) EXPECT_TRUE(layout.sliceView(n)->isVisible());
  EXPECT_TRUE(layout.threeDView()->isVisible());
  EXPECT_EQ(layout.sliceView("nope"), nullptr);
}

TEST(ViewLayout, VolumeAppearsInAllViewsAndPlacementIsForwarded) {
  vtkNew<Scene> scene;
  ViewLayout layout;
  layout.resize(900, 700);
  layout.show();
  layout.setScene(scene);
  scene->setLayout("fourUp");
  QApplication::processEvents();
  VolumeNode* ct = addPhantomCT(scene);
  for (SliceView* v : layout.sliceViews()) EXPECT_EQ(v->backgroundVolume(), ct);
  layout.resetViews();
  SliceView* sagittal = layout.sliceView("sagittal");
  sagittal->jumpTo({0, 0, 0});
  QImage img = grabAs(*sagittal, "layout_sagittal");
  const QPoint sphere = sagittal->lpsToWidget({0, 0, 0}).toPoint();
  EXPECT_EQ(qRed(img.pixel(sphere)), 255);
  // The slice planes in 3D: the axial plane through the sphere, seen from the front.
  layout.threeDView()->setSlicePlanesVisible(true);
  layout.sliceView("axial")->jumpTo({0, 0, 0});
  img = grabAs(*layout.threeDView(), "layout_threed_planes");
  EXPECT_TRUE(layout.threeDView()->slicePlanesVisible());

  layout.setPlacementMode(true);
  QSignalSpy spy(&layout, &ViewLayout::pointPlaced);
  SliceView* axial = layout.sliceView("axial");
  grab(*axial);
  const Vec3 target{3, 4, axial->sliceOffset()};
  sendMouse(axial, QEvent::MouseButtonPress, axial->lpsToWidget(target), Qt::LeftButton, Qt::LeftButton);
  sendMouse(axial, QEvent::MouseButtonRelease, axial->lpsToWidget(target), Qt::LeftButton, Qt::NoButton);
  ASSERT_EQ(spy.count(), 1);
  EXPECT_EQ(spy.at(0).at(1).toString(), "axial");
  const Vec3 got = spy.at(0).at(0).value<Vec3>();
  EXPECT_NEAR(got[0], 3, 0.5);
  EXPECT_NEAR(got[1], 4, 0.5);
}

TEST(VtkOpenGLWidget, RendersTheRendererBackgroundAndCountsRenders) {
  VtkOpenGLWidget w;
  w.setObjectName("plain");
  w.resize(120, 90);
  w.renderer()->SetBackground(0.2, 0.8, 0.4);
  QImage img = grab(w);
  ASSERT_EQ(img.size(), QSize(120, 90) * w.devicePixelRatioF());
  for (QPoint p : {QPoint(1, 1), QPoint(60, 45), QPoint(118, 88)}) {
    EXPECT_NEAR(qRed(img.pixel(p)), 0.2 * 255, 2);
    EXPECT_NEAR(qGreen(img.pixel(p)), 0.8 * 255, 2);
    EXPECT_NEAR(qBlue(img.pixel(p)), 0.4 * 255, 2);
    EXPECT_EQ(qAlpha(img.pixel(p)), 255);
  }
  const int n = w.renderCount();
  w.renderNow();
  EXPECT_EQ(w.renderCount(), n + 1);
  EXPECT_FALSE(w.needsRender());
}
