// 3D view: a model over the gradient background, picking in placement mode,
// segment surfaces and markups.
#include <QSignalSpy>
#include <QTest>
#include <gtest/gtest.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include "ViewTestUtils.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "views/ThreeDView.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

struct ThreeDFixture : ::testing::Test {
  vtkNew<Scene> scene;
  ThreeDView view;
  void SetUp() override {
    view.resize(400, 400);
    view.show();
    view.setScene(scene);
    QApplication::processEvents();
  }
  ModelNode* addSphere(const Vec3& c, double r, const Color& color) { return test::addSphere(scene, c, r, color); }
};

bool isRed(QRgb c) { return qRed(c) > 150 && qGreen(c) < 60 && qBlue(c) < 60; }

} // namespace

TEST_F(ThreeDFixture, RedSphereOverBackground) {
  addSphere({0, 0, 0}, 20, {1, 0, 0});
  view.resetCamera();
  const QImage img = grabAs(view, "threed_sphere");
  EXPECT_TRUE(isRed(img.pixel(200, 200))) << std::hex << img.pixel(200, 200);
  // Top-left corner: the gradient's top colour (0.45, 0.50, 0.65).
  const QRgb corner = img.pixel(2, 2);
  EXPECT_NEAR(qRed(corner), 0.45 * 255, 12);
  EXPECT_NEAR(qGreen(corner), 0.50 * 255, 12);
  EXPECT_NEAR(qBlue(corner), 0.65 * 255, 12);
  // Hiding the model through its display node clears the centre.
  scene->nodesOfType<ModelNode>()[0]->displayNode()->setVisible(false);
  EXPECT_FALSE(isRed(grab(view).pixel(200, 200)));
}

TEST_F(ThreeDFixture, CameraPresetsLookFromThePatientSides) {
  // A red sphere on the patient's left (+x), a blue one on the right.
  addSphere({40, 0, 0}, 10, {1, 0, 0});
  addSphere({-40, 0, 0}, 10, {0, 0, 1});
  view.setCameraPreset(ThreeDView::CameraPreset::Anterior);
  QImage img = grabAs(view, "threed_anterior");
  // Seen from the front, the patient's left is on the screen's right.
  int redRight = 0, redLeft = 0;
  for (int x = 0; x < 400; ++x) (isRed(img.pixel(x, 200)) ? (x > 200 ? redRight : redLeft) : redLeft) += 0;
  for (int x = 0; x < 400; ++x)
    if (isRed(img.pixel(x, 200))) (x > 200 ? redRight : redLeft)++;
  EXPECT_GT(redRight, 10);
  EXPECT_EQ(redLeft, 0);
  view.setCameraPreset(ThreeDView::CameraPreset::Posterior);
  img = grab(view);
  redRight = redLeft = 0;
  for (int x = 0; x < 400; ++x)
    if (isRed(img.pixel(x, 200))) (x > 200 ? redRight : redLeft)++;
  EXPECT_GT(redLeft, 10);
  EXPECT_EQ(redRight, 0);
}

TEST_F(ThreeDFixture, PlacementPicksTheSurface) {
  addSphere({5, -3, 2}, 20, {1, 0, 0});
  view.setCameraPreset(ThreeDView::CameraPreset::Anterior);
  grab(view);
  view.setPlacementMode(true);
  QSignalSpy spy(&view, &ThreeDView::pointPlaced);
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, QPoint(200, 200));
  ASSERT_EQ(spy.count(), 1);
  const Vec3 p = spy.at(0).at(0).value<Vec3>();
  EXPECT_EQ(spy.at(0).at(1).toString(), "3d");
  // Anterior view: the front of the sphere (−y side), on its surface.
  const double r = std::sqrt((p[0] - 5) * (p[0] - 5) + (p[1] + 3) * (p[1] + 3) + (p[2] - 2) * (p[2] - 2));
  EXPECT_NEAR(r, 20, 0.3);
  EXPECT_LT(p[1], -3 - 15);
  // A click on the background places nothing.
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, QPoint(3, 3));
  EXPECT_EQ(spy.count(), 1);
}

TEST_F(ThreeDFixture, SegmentSurfaceAndMarkups) {
  VolumeNode* ct = addPhantomCT(scene);
  auto seg = vtkSmartPointer<SegmentationNode>::New();
  int dims[3];
  ct->imageData()->GetDimensions(dims);
  seg->setGrid(dims, ct->geometry());
  scene->addNode(seg);
  seg->ensureDisplayNode();
  const std::string id = seg->addSegment("sphere", {0, 1, 0});
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->SetDimensions(dims);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  const short* v = static_cast<short*>(ct->imageData()->GetScalarPointer());
  auto* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  for (vtkIdType i = 0; i < ct->imageData()->GetNumberOfPoints(); ++i) m[i] = v[i] == 300;
  seg->setSegmentMask(id, mask);
  view.resetCamera();
  QImage img = grabAs(view, "threed_segment");
  const QRgb c = img.pixel(200, 200);
  EXPECT_GT(qGreen(c), 120);
  EXPECT_LT(qRed(c), 80);

  // A markup point in front of the surface: its glyph covers the centre.
  auto markups = vtkSmartPointer<MarkupsNode>::New();
  scene->addNode(markups);
  markups->ensureDisplayNode();
  markups->addPoint({0, -12, 0});
  img = grabAs(view, "threed_markup");
  const QRgb g = img.pixel(200, 200);
  EXPECT_GT(qRed(g), 150);  // selected colour (1, 0.5, 0.5)
  EXPECT_LT(qGreen(g), qRed(g) - 40);
}

TEST_F(ThreeDFixture, ActiveScalarsUseTheColourMap) {
  ModelNode* model = addSphere({0, 0, 0}, 20, {1, 1, 1});
  // Point scalars = x (patient left positive): rainbow maps low to blue, high to red.
  vtkPolyData* mesh = model->polyData();
  vtkNew<vtkDoubleArray> x;
  x->SetName("x");
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) x->InsertNextValue(mesh->GetPoint(i)[0]);
  mesh->GetPointData()->AddArray(x);
  auto* d = ModelDisplayNode::SafeDownCast(model->displayNode());
  d->setColorMap("rainbow");
  d->setActiveScalars("x");
  view.setCameraPreset(ThreeDView::CameraPreset::Anterior);
  const QImage img = grabAs(view, "threed_scalars");
  // Anterior view: patient left (+x, high) on the screen's right.
  const QRgb right = img.pixel(285, 200), left = img.pixel(115, 200);
  EXPECT_GT(qRed(right), qBlue(right) + 60) << std::hex << right;
  EXPECT_GT(qBlue(left), qRed(left) + 60) << std::hex << left;
}

TEST_F(ThreeDFixture, LargeLabelMapIsMeshedInTheBackground) {
  // 160 x 160 x 100 voxels: above the size meshed on the GUI thread.
  ImageGeometry g;
  g.origin = {-40, -40, -25};
  g.spacing = {0.5, 0.5, 0.5};
  const int dims[3] = {160, 160, 100};
  auto seg = vtkSmartPointer<SegmentationNode>::New();
  seg->setGrid(dims, g);
  scene->addNode(seg);
  seg->ensureDisplayNode();
  const std::string id = seg->addSegment("ball", {0, 1, 0});
  auto mask = maskWhere(dims, [&](int i, int j, int k) {
    const Vec3 p = g.indexToPhysical({double(i), double(j), double(k)});
    return p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 15 * 15;
  });
  seg->setSegmentMask(id, mask);
  view.waitForSegmentSurfaces();
  view.resetCamera();
  const QRgb c = grabAs(view, "threed_background_surface").pixel(200, 200);
  EXPECT_GT(qGreen(c), 120) << std::hex << c;
  EXPECT_LT(qRed(c), 80) << std::hex << c;
  // Removing the node while nothing is pending leaves an empty view.
  scene->removeNode(seg);
  EXPECT_LT(qGreen(grab(view).pixel(200, 200)), 120);
}

TEST_F(ThreeDFixture, ScalarBarShowsTheColourMap) {
  ModelNode* model = addSphere({0, 0, 0}, 20, {1, 1, 1});
  vtkPolyData* mesh = model->polyData();
  vtkNew<vtkDoubleArray> x;
  x->SetName("SignedDistance");
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) x->InsertNextValue(mesh->GetPoint(i)[0] / 5);
  mesh->GetPointData()->AddArray(x);
  auto* d = ModelDisplayNode::SafeDownCast(model->displayNode());
  d->setColorMap("diverging");
  d->setActiveScalars("SignedDistance");
  d->setScalarRange(-4, 4);
  view.setCameraPreset(ThreeDView::CameraPreset::Anterior);
  auto barPixels = [](const QImage& img) {
    // The bar sits at the right edge (x > 88 % of the width).
    int blue = 0, red = 0;
    for (int y = 40; y < 360; ++y)
      for (int xpx = 352; xpx < 400; ++xpx) {
        const QRgb c = img.pixel(xpx, y);
        blue += qBlue(c) > 150 && qRed(c) < 110;
        red += qRed(c) > 150 && qBlue(c) < 80 && qGreen(c) < 80;
      }
    return std::make_pair(blue, red);
  };
  auto [blueOff, redOff] = barPixels(grab(view));
  EXPECT_EQ(redOff, 0);
  d->setScalarBarVisible(true);
  d->setScalarBarTitle("mm");
  auto [blue, red] = barPixels(grabAs(view, "threed_scalar_bar"));
  EXPECT_GT(blue, 20);
  EXPECT_GT(red, 20);
  // Diverging map on the model: patient left (+x) red, right blue.
  const QImage img = grab(view);
  const QRgb right = img.pixel(270, 200), left = img.pixel(130, 200);
  EXPECT_GT(qRed(right), qBlue(right) + 40) << std::hex << right;
  EXPECT_GT(qBlue(left), qRed(left) + 40) << std::hex << left;
}
