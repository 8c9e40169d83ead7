// Slice views stack foreground volumes and segmentation fills in scene
// order: an overlay volume added after a segmentation is drawn over its
// fill, one added before it under it.
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkImageReslice.h> // SliceDisplayableManagers.h needs it complete

#include "SliceViewFixture.h"
#include "ViewTestUtils.h"
#include "scene/MarkupsNode.h"
#include "scene/SegmentationNode.h"
#include "views/SliceDisplayableManagers.h"
#include "views/SliceView.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

struct LayerOrder : SliceViewFixture {
  VolumeNode* ct = nullptr;
  void SetUp() override {
    SliceViewFixture::SetUp();
    ct = addPhantomCT(scene);
    view.jumpTo({0, 0, 0});
    QApplication::processEvents();
  }
  // An opaque green segment over the whole grid.
  void addSegmentation() {
    auto seg = vtkSmartPointer<SegmentationNode>::New();
    int dims[3];
    ct->imageData()->GetDimensions(dims);
    seg->setGrid(dims, ct->geometry());
    scene->addNode(seg);
    auto* d = SegmentationDisplayNode::SafeDownCast(seg->ensureDisplayNode());
    d->setFillOpacity2D(1.0);
    d->setOutline2D(false);
    const std::string id = seg->addSegment("all", {0, 1, 0});
    seg->setSegmentMask(id, maskWhere(dims, [](int, int, int) { return true; }));
  }
  // A white overlay volume on the CT's grid (blended at half opacity).
  void addOverlay() {
    auto img = vtkSmartPointer<vtkImageData>::New();
    img->DeepCopy(ct->imageData());
    auto* p = static_cast<short*>(img->GetScalarPointer());
    std::fill(p, p + img->GetNumberOfPoints(), short(1000));
    auto v = vtkSmartPointer<VolumeNode>::New();
    v->setName("Overlay");
    v->setImageData(img, ct->geometry());
    scene->addNode(v);
    VolumeDisplayNode::SafeDownCast(v->ensureDisplayNode())->setWindowLevel(400, 40);
  }
  QRgb centre() {
    const QImage img = grab(view);
    return img.pixel(view.lpsToWidget(ct->geometry().indexToPhysical({20, 20, 10})).toPoint());
  }
};

} // namespace

TEST_F(LayerOrder, OverlayAddedAfterASegmentationIsDrawnOverItsFill) {
  addSegmentation();
  QRgb c = centre();
  ASSERT_GT(qGreen(c), 200); // the opaque fill hides the CT
  ASSERT_LT(qRed(c), 20);
  addOverlay();
  c = centre();
  // White at half opacity over the green fill.
  EXPECT_NEAR(qRed(c), 128, 25);
  EXPECT_GT(qGreen(c), 200);
}

TEST_F(LayerOrder, SegmentationAddedAfterAnOverlayIsDrawnOverIt) {
  addOverlay();
  addSegmentation();
  const QRgb c = centre();
  EXPECT_LT(qRed(c), 20); // the opaque fill covers the overlay
  EXPECT_GT(qGreen(c), 200);
  // Removing the segmentation shows the overlay again.
  scene->removeNode(scene->nodesOfType<SegmentationNode>().front());
  EXPECT_GT(qRed(centre()), 100);
}

TEST(OverlayZ, RanksTheVolumesAndSegmentationsInSceneOrderInOneWalk) {
  vtkNew<Scene> scene;
  VolumeNode* ct = addPhantomCT(scene);
  scene->addNew<MarkupsNode>("points"); // not an overlay: no rank
  auto* seg = scene->addNew<SegmentationNode>("seg");
  auto* second = addPhantomCT(scene);
  const auto z = overlayZs(scene);
  ASSERT_EQ(z.size(), 3u);
  EXPECT_DOUBLE_EQ(z.at(ct), layerZ::Foreground);
  EXPECT_DOUBLE_EQ(z.at(seg), layerZ::Foreground + 0.01);
  EXPECT_DOUBLE_EQ(z.at(second), layerZ::Foreground + 0.02);
  EXPECT_LT(z.at(second), layerZ::SegmentOutline);
  EXPECT_TRUE(overlayZs(nullptr).empty());
}
