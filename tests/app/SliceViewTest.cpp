// Slice view: window/level greys, physical placement, oblique reslicing,
// segmentation overlay, scrolling, the linked cursor and markup dragging.
#include <cmath>

#include <QSignalSpy>
#include <QTest>
#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include "SliceViewFixture.h"
#include "ViewTestUtils.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "views/SliceCursor.h"
#include "views/SliceView.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

int grey(const QImage& img, QPointF p) { return qRed(img.pixel(int(p.x()), int(p.y()))); }

using SliceFixture = SliceViewFixture;

} // namespace

TEST_F(SliceFixture, WindowLevelGreys) {
  VolumeNode* ct = addPhantomCT(scene); // added after setScene: the view picks it up itself
  ASSERT_EQ(view.backgroundVolume(), ct);
  view.jumpTo({0, 0, 0});
  const QPointF sphere = view.lpsToWidget({0, 0, 0});
  const QPointF box = view.lpsToWidget({15, 18, 0});
  const QPointF air = view.lpsToWidget({-28, -35, 0});
  QImage img = grabAs(view, "axial_wl400");
  EXPECT_NEAR(grey(img, sphere), greyOf(300, 400, 40), 2); // saturates at 255
  EXPECT_NEAR(grey(img, box), greyOf(100, 400, 40), 2);
  EXPECT_EQ(grey(img, air), 0);
  EXPECT_EQ(qRed(img.pixel(int(sphere.x()), int(sphere.y()))), qGreen(img.pixel(int(sphere.x()), int(sphere.y()))));

  ct->volumeDisplay()->setWindowLevel(1000, 200);
  img = grabAs(view, "axial_wl1000");
  EXPECT_NEAR(grey(img, sphere), greyOf(300, 1000, 200), 2);
  EXPECT_NEAR(grey(img, box), greyOf(100, 1000, 200), 2);
  EXPECT_EQ(grey(img, air), 0);
  EXPECT_TRUE(view.annotationText().contains("W 1000 L 200")) << view.annotationText().toStdString();
}

TEST_F(SliceFixture, PresetsAreTheCTPresets) {
  const auto& p = SliceView::windowLevelPresets();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "abdomen");
  EXPECT_DOUBLE_EQ(p[1].window, 150);
  EXPECT_DOUBLE_EQ(p[1].level, 90);
  EXPECT_DOUBLE_EQ(p[3].level, -600);
}

TEST_F(SliceFixture, PlacementGivesExactPhysicalPosition) {
  addPhantomCT(scene);
  view.jumpTo({0, 0, 4});
  view.setPlacementMode(true);
  grab(view);
  QSignalSpy spy(&view, &SliceView::pointPlaced);
  const QPoint click(137, 251);
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, click);
  ASSERT_EQ(spy.count(), 1);
  const Vec3 got = spy.at(0).at(0).value<Vec3>();
  EXPECT_EQ(spy.at(0).at(1).toString(), "axial");

  // Independent expectation from the parallel camera: pixel centre of the
  // clicked pixel, screen right = +x (patient left), screen up = −y (anterior).
  vtkCamera* cam = view.renderer()->GetActiveCamera();
  double f[3];
  cam->GetFocalPoint(f);
  const double mmPerPx = 2 * cam->GetParallelScale() / view.height();
  const double u = f[0] + (click.x() - view.width() / 2.0) * mmPerPx;
  const double v = f[1] + (view.height() / 2.0 - click.y()) * mmPerPx;
  EXPECT_NEAR(got[0], u, mmPerPx / 2);
  EXPECT_NEAR(got[1], -v, mmPerPx / 2);
  EXPECT_DOUBLE_EQ(got[2], 4.0);

  // Round trip through a physical point.
  const Vec3 p{7.5, -12.25, 4};
  spy.clear();
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, view.lpsToWidget(p).toPoint());
  ASSERT_EQ(spy.count(), 1);
  const Vec3 q = spy.at(0).at(0).value<Vec3>();
  EXPECT_NEAR(q[0], p[0], mmPerPx / 2 + 1e-9);
  EXPECT_NEAR(q[1], p[1], mmPerPx / 2 + 1e-9);
}

TEST_F(SliceFixture, ObliqueVolumeIsReslicedInPhysicalSpace) {
  // 30° rotation about z; a bright blob at a known voxel.
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(60, 60, 20);
  img->AllocateScalars(VTK_SHORT, 1);
  auto* s = static_cast<short*>(img->GetScalarPointer());
  const int bi = 45, bj = 15, bk = 10;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 60; ++j)
      for (int i = 0; i < 60; ++i)
        *s++ = (std::abs(i - bi) <= 2 && std::abs(j - bj) <= 2 && std::abs(k - bk) <= 1) ? 1000 : -1000;
  ImageGeometry g;
  g.origin = {10, -20, 5};
  g.spacing = {1, 1, 2};
  const double a = M_PI / 6;
  g.direction = {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}};
  auto vol = vtkSmartPointer<VolumeNode>::New();
  vol->setImageData(img, g);
  scene->addNode(vol);
  vol->ensureDisplayNode();
  const Vec3 blob = g.indexToPhysical({double(bi), double(bj), double(bk)});
  // Where the blob would be if the direction were ignored.
  const Vec3 naive{g.origin[0] + bi, g.origin[1] + bj, g.origin[2] + 2.0 * bk};
  view.jumpTo(blob);
  const QImage im = grabAs(view, "axial_oblique");
  EXPECT_GT(grey(im, view.lpsToWidget(blob)), 250);
  EXPECT_EQ(grey(im, view.lpsToWidget(naive)), 0);
  // Inside the rotated grid but away from the blob: air.
  EXPECT_EQ(grey(im, view.lpsToWidget(g.indexToPhysical({20, 40, double(bk)}))), 0);
}

TEST_F(SliceFixture, SegmentationOverlayColour) {
  VolumeNode* ct = addPhantomCT(scene);
  auto seg = vtkSmartPointer<SegmentationNode>::New();
  int dims[3];
  ct->imageData()->GetDimensions(dims);
  seg->setGrid(dims, ct->geometry());
  scene->addNode(seg);
  auto* d = SegmentationDisplayNode::SafeDownCast(seg->ensureDisplayNode());
  d->setFillOpacity2D(0.5);
  d->setOutline2D(false);
  const std::string id = seg->addSegment("lesion", {0, 1, 0});
  // Label a block in the air (black under the overlay): index 2..12 in i, j.
  seg->setSegmentMask(id, maskWhere(dims, [](int i, int j, int) { return i >= 2 && i <= 12 && j >= 2 && j <= 12; }));
  view.jumpTo({0, 0, 0});
  const QPointF inside = view.lpsToWidget(ct->geometry().indexToPhysical({7, 7, 10}));
  const QPointF outside = view.lpsToWidget(ct->geometry().indexToPhysical({7, 20, 10}));
  QImage img = grabAs(view, "axial_segmentation");
  const QRgb in = img.pixel(inside.toPoint()), out = img.pixel(outside.toPoint());
  EXPECT_NEAR(qGreen(in), 0.5 * 255, 15);
  EXPECT_LT(qRed(in), 20);
  EXPECT_LT(qBlue(in), 20);
  EXPECT_EQ(qGreen(out), 0);

  // Outline only: the interior is no longer tinted, the border is.
  d->setFill2D(false);
  d->setOutline2D(true);
  img = grabAs(view, "axial_segmentation_outline");
  EXPECT_EQ(qGreen(img.pixel(inside.toPoint())), 0);
  const QPointF edge = view.lpsToWidget(ct->geometry().indexToPhysical({12.5, 7, 10}));
  int maxGreen = 0;
  for (int dx = -3; dx <= 3; ++dx) maxGreen = std::max(maxGreen, qGreen(img.pixel(int(edge.x()) + dx, int(edge.y()))));
  EXPECT_GT(maxGreen, 150);
}

TEST_F(SliceFixture, ScrollingMovesByOneSpacing) {
  addPhantomCT(scene);
  view.jumpTo({0, 0, 0});
  const int index = view.sliceIndex();
  const double z = view.sliceOffset();
  EXPECT_DOUBLE_EQ(view.sliceSpacing(), 2.0);
  const QPointF c(200, 200);
  QWheelEvent up(c, view.mapToGlobal(c), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                 Qt::NoScrollPhase, false);
  QApplication::sendEvent(&view, &up);
  EXPECT_DOUBLE_EQ(view.sliceOffset(), z + 2.0);
  EXPECT_EQ(view.sliceIndex(), index + 1);
  QTest::keyClick(&view, Qt::Key_Down);
  QTest::keyClick(&view, Qt::Key_PageDown);
  EXPECT_DOUBLE_EQ(view.sliceOffset(), z - 2.0);
  EXPECT_EQ(view.sliceIndex(), index - 1);
  EXPECT_TRUE(view.annotationText().contains(QString("Slice %1/40").arg(index))) << view.annotationText().toStdString();
}

TEST_F(SliceFixture, WindowLevelDrag) {
  VolumeNode* ct = addPhantomCT(scene);
  grab(view);
  const QPointF p(200, 200);
  sendMouse(&view, QEvent::MouseButtonPress, p, Qt::LeftButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseMove, p + QPointF(50, -20), Qt::NoButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseButtonRelease, p + QPointF(50, -20), Qt::LeftButton, Qt::NoButton);
  EXPECT_GT(ct->volumeDisplay()->window(), 400); // right: wider
  EXPECT_GT(ct->volumeDisplay()->level(), 40);   // up: higher level
}

TEST_F(SliceFixture, LinkedCursorMovesOtherViews) {
  addPhantomCT(scene);
  SliceCursor cursor;
  SliceView sagittal(SliceView::Orientation::Sagittal), coronal(SliceView::Orientation::Coronal);
  for (SliceView* v : {&view, &sagittal, &coronal}) {
    v->resize(300, 300);
    v->show();
    v->setScene(scene);
    v->setSliceCursor(&cursor);
  }
  view.jumpTo({0, 0, 4});
  grab(view);
  const Vec3 target{10, -15, 4};
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, view.lpsToWidget(target).toPoint());
  ASSERT_TRUE(cursor.isSet());
  const double mmPerPx = 2 * view.renderer()->GetActiveCamera()->GetParallelScale() / view.height();
  EXPECT_NEAR(cursor.position()[0], 10, mmPerPx);
  EXPECT_NEAR(sagittal.sliceOffset(), cursor.position()[0], 1e-9); // sagittal scrolls along x
  EXPECT_NEAR(coronal.sliceOffset(), cursor.position()[1], 1e-9);  // coronal along y
  EXPECT_DOUBLE_EQ(view.sliceOffset(), 4);                          // the clicked view stays
  // The crosshair is drawn in the other views at the cursor.
  const QImage img = grabAs(coronal, "coronal_crosshair");
  const QPointF c = coronal.lpsToWidget(cursor.position());
  int best = -255;
  for (int dy = -1; dy <= 1; ++dy) {
    const QRgb px = img.pixel(int(c.x()) + 40, int(c.y()) + dy);
    best = std::max(best, qRed(px) - qBlue(px));
  }
  EXPECT_GT(best, 40); // a yellow line over grey/black
}

TEST_F(SliceFixture, MarkupsShownOnTheirSliceAndDraggable) {
  addPhantomCT(scene);
  auto markups = vtkSmartPointer<MarkupsNode>::New();
  markups->setName("F");
  scene->addNode(markups);
  markups->ensureDisplayNode();
  const Vec3 p{-10, 20, 0};
  markups->addPoint(p);
  view.jumpTo(p);
  const QPointF w = view.lpsToWidget(p);
  auto reddish = [&](const QImage& img) {
    int n = 0;
    for (int dy = -15; dy <= 15; ++dy)
      for (int dx = -15; dx <= 15; ++dx) {
        const QRgb c = img.pixel(int(w.x()) + dx, int(w.y()) + dy);
        n += qRed(c) > 180 && qGreen(c) < 160 && qBlue(c) < 160;
      }
    return n;
  };
  EXPECT_GT(reddish(grabAs(view, "axial_markup")), 5);
  view.scrollSlices(3); // 6 mm away: hidden
  EXPECT_EQ(reddish(grab(view)), 0);
  view.jumpTo(p);
  grab(view);

  // Drag the point 20 px to the right: +x by 20 px worth of mm; undoable.
  const double mmPerPx = 2 * view.renderer()->GetActiveCamera()->GetParallelScale() / view.height();
  sendMouse(&view, QEvent::MouseButtonPress, w, Qt::LeftButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseMove, w + QPointF(20, 0), Qt::NoButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseButtonRelease, w + QPointF(20, 0), Qt::LeftButton, Qt::NoButton);
  EXPECT_NEAR(markups->point(0).position[0], p[0] + 20 * mmPerPx, mmPerPx);
  EXPECT_NEAR(markups->point(0).position[1], p[1], mmPerPx);
  ASSERT_TRUE(scene->undoStack().canUndo());
  scene->undoStack().undo();
  auto* restored = MarkupsNode::SafeDownCast(scene->nodeByID(markups->id()));
  ASSERT_NE(restored, nullptr);
  EXPECT_NEAR(restored->point(0).position[0], p[0], 1e-9);
}

TEST_F(SliceFixture, BatchProcessingDefersUpdates) {
  scene->startBatch();
  addPhantomCT(scene);
  EXPECT_EQ(view.backgroundVolume(), nullptr);
  scene->endBatch();
  EXPECT_NE(view.backgroundVolume(), nullptr);
}

TEST_F(SliceFixture, ModelIntersectionIsDrawn) {
  addPhantomCT(scene);
  vtkNew<vtkSphereSource> src;
  src->SetRadius(10);
  src->SetThetaResolution(64);
  src->SetPhiResolution(64);
  src->Update();
  auto model = vtkSmartPointer<ModelNode>::New();
  model->setPolyData(src->GetOutput());
  scene->addNode(model);
  auto* d = ModelDisplayNode::SafeDownCast(model->ensureDisplayNode());
  d->setColor({0, 0, 1});
  view.jumpTo({0, 0, 0});
  auto blueNear = [&](const QImage& img, const Vec3& p) {
    const QPointF w = view.lpsToWidget(p);
    int best = 0;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const QRgb c = img.pixel(int(w.x()) + dx, int(w.y()) + dy);
        best = std::max(best, qBlue(c) - qRed(c));
      }
    return best;
  };
  QImage img = grabAs(view, "axial_model_cut");
  EXPECT_GT(blueNear(img, {10, 0, 0}), 150);
  EXPECT_GT(blueNear(img, {0, -10, 0}), 150);
  EXPECT_LT(blueNear(img, {0, 0, 0}), 20); // only the outline, not a fill
  d->setSliceIntersectionVisible(false);
  img = grab(view);
  EXPECT_LT(blueNear(img, {10, 0, 0}), 20);
}

TEST_F(SliceFixture, CurveCrossingTheSliceIsDrawn) {
  addPhantomCT(scene);
  auto curve = vtkSmartPointer<MarkupsNode>::New();
  curve->setType(MarkupsNode::Type::OpenCurve);
  scene->addNode(curve);
  auto* d = MarkupsDisplayNode::SafeDownCast(curve->ensureDisplayNode());
  d->setColor({0, 1, 0});
  // Crosses z = 0 between x = -10 and x = 10, far from its control points.
  curve->addPoint({-10, 10, -20});
  curve->addPoint({10, 10, 20});
  view.jumpTo({0, 0, 0});
  const QImage img = grabAs(view, "axial_curve");
  const QPointF w = view.lpsToWidget({0, 10, 0});
  int best = 0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) best = std::max(best, qGreen(img.pixel(int(w.x()) + dx, int(w.y()) + dy)) - qRed(img.pixel(int(w.x()) + dx, int(w.y()) + dy)));
  EXPECT_GT(best, 100);
  // Far along the curve's projection (outside the slab) nothing is drawn.
  const QPointF far = view.lpsToWidget({-8, 10, 0});
  EXPECT_LT(qGreen(img.pixel(far.toPoint())) - qRed(img.pixel(far.toPoint())), 20);
}

TEST_F(SliceFixture, RemovedVolumeDisappears) {
  VolumeNode* ct = addPhantomCT(scene);
  view.jumpTo({0, 0, 0});
  const QPointF sphere = view.lpsToWidget({0, 0, 0});
  EXPECT_EQ(grey(grab(view), sphere), 255);
  scene->removeNodeAndDisplays(ct);
  EXPECT_EQ(view.backgroundVolume(), nullptr);
  EXPECT_EQ(grey(grab(view), sphere), 0);
}

TEST_F(SliceFixture, ForegroundVolumeBlendsAndHidesOffItsGrid) {
  VolumeNode* ct = addPhantomCT(scene);
  // A second, small volume of 1000 HU covering z in [-3, 3] around the origin.
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(10, 10, 3);
  img->AllocateScalars(VTK_SHORT, 1);
  for (vtkIdType i = 0; i < img->GetNumberOfPoints(); ++i) static_cast<short*>(img->GetScalarPointer())[i] = 1000;
  ImageGeometry g;
  g.origin = {-25, -30, -2};
  g.spacing = {1, 1, 2};
  auto fg = vtkSmartPointer<VolumeNode>::New();
  fg->setImageData(img, g);
  scene->addNode(fg);
  fg->ensureDisplayNode();
  ASSERT_EQ(view.backgroundVolume(), ct);
  view.jumpTo({0, 0, 0});
  const QPointF onFg = view.lpsToWidget({-22, -27, 0}); // air in the CT
  EXPECT_NEAR(grey(grabAs(view, "axial_foreground"), onFg), 0.5 * 255, 4);
  view.jumpTo({0, 0, 10}); // off the foreground's grid: the CT shows
  const QPointF box = view.lpsToWidget({15, 18, 10});
  EXPECT_NEAR(grey(grab(view), box), greyOf(100, 400, 40), 2);
}
