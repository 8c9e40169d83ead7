// The Review module's logic: metrics and distance map of a shifted ball,
// the review display (contours, distance model, hidden inputs) and label
// map references.
#include <cmath>

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "ReviewLogic.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

using namespace hepatica;

namespace {

constexpr int kDims[3] = {60, 60, 40};

ImageGeometry grid() {
  ImageGeometry g;
  g.origin = {-30, -30, -30};
  g.spacing = {1, 1, 1.5};
  return g;
}

vtkSmartPointer<vtkImageData> ball(const Vec3& c, double r, int value = 1, int type = VTK_UNSIGNED_CHAR) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(kDims);
  img->AllocateScalars(type, 1);
  const ImageGeometry g = grid();
  for (int k = 0; k < kDims[2]; ++k)
    for (int j = 0; j < kDims[1]; ++j)
      for (int i = 0; i < kDims[0]; ++i) {
        const Vec3 p = g.indexToPhysical({double(i), double(j), double(k)});
        const double d2 = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]);
        img->SetScalarComponentFromDouble(i, j, k, 0, d2 <= r * r ? value : 0);
      }
  return img;
}

struct Review : ::testing::Test {
  vtkNew<Scene> scene;
  ReviewLogic logic{scene};
  SegmentationNode* seg = nullptr;
  SegmentationNode* ref = nullptr;
  std::string segId, refId;

  SegmentationNode* addSegmentation(const std::string& name, vtkImageData* mask, std::string& id) {
    auto* s = scene->addNew<SegmentationNode>(name);
    s->setGrid(kDims, grid());
    s->ensureDisplayNode();
    id = s->addSegment("Liver", {0.8, 0.4, 0.3});
    s->setSegmentMask(id, mask);
    return s;
  }
  void SetUp() override {
    seg = addSegmentation("Auto", ball({2, 0, 0}, 12), segId);
    ref = addSegmentation("Truth", ball({0, 0, 0}, 12), refId);
  }
  ReviewLogic::Inputs inputs() const { return {seg->id(), segId, ref->id(), refId, 0}; }
};

} // namespace

TEST_F(Review, MetricsAndDistanceMapOfAShiftedBall) {
  const ReviewLogic::Job job = logic.prepare(inputs());
  const ReviewLogic::Result r = ReviewLogic::compute(job);
  const SegmentationMetrics direct = evaluateSegmentation(*seg, segId, *ref, refId);
  EXPECT_DOUBLE_EQ(r.metrics.voe, direct.voe);
  EXPECT_DOUBLE_EQ(r.metrics.asd, direct.asd);
  EXPECT_GT(r.metrics.voe, 5);
  EXPECT_NEAR(r.metrics.rvd, 0, 3);
  EXPECT_NEAR(r.distance.maximum, 2, 0.6);
  EXPECT_NEAR(r.distance.minimum, -2, 0.6);
  EXPECT_GE(r.colourRangeMM, 1.0);
  Vec3 worst;
  ASSERT_TRUE(ReviewLogic::largestErrorPoint(r, job.segmentationGeometry, worst));
  EXPECT_NEAR(std::abs(worst[0] - 2), 12, 2); // a pole on the shift axis
}

TEST_F(Review, ShowDrawsContoursAndTheDistanceMapAndClearRestores) {
  const size_t steps = scene->undoStack().size();
  const ReviewLogic::Job job = logic.prepare(inputs());
  logic.show(job, ReviewLogic::compute(job));
  SegmentationNode* contours = logic.contours();
  ASSERT_NE(contours, nullptr);
  EXPECT_TRUE(contours->hideFromEditors());
  ASSERT_EQ(contours->segments().size(), 2u);
  EXPECT_EQ(contours->segmentByName("Reference")->color, ReviewLogic::kReferenceColor);
  EXPECT_EQ(contours->segmentByName("Segmentation")->color, ReviewLogic::kSegmentationColor);
  EXPECT_EQ(contours->voxelCount(contours->segmentByName("Reference")->id), ref->voxelCount(refId));
  EXPECT_EQ(contours->voxelCount(contours->segmentByName("Segmentation")->id), seg->voxelCount(segId));
  auto* cd = SegmentationDisplayNode::SafeDownCast(contours->displayNode());
  EXPECT_FALSE(cd->fill2D());
  EXPECT_TRUE(cd->outline2D());
  EXPECT_FALSE(cd->visible3D());

  ModelNode* model = logic.distanceModel();
  ASSERT_NE(model, nullptr);
  EXPECT_NE(model->polyData()->GetPointData()->GetArray(kSignedDistanceArray), nullptr);
  auto* md = model->modelDisplay();
  EXPECT_EQ(md->activeScalars(), kSignedDistanceArray);
  EXPECT_EQ(md->colorMap(), "diverging");
  EXPECT_TRUE(md->scalarBarVisible());
  EXPECT_DOUBLE_EQ(md->scalarRange()[0], -md->scalarRange()[1]);

  EXPECT_FALSE(seg->displayNode()->visible());
  EXPECT_FALSE(ref->displayNode()->visible());
  EXPECT_EQ(scene->undoStack().size(), steps); // reviewing is no edit

  // A second review replaces the first display.
  logic.show(job, ReviewLogic::compute(job));
  EXPECT_EQ(scene->nodesOfType<ModelNode>().size(), 1u);
  logic.clear();
  EXPECT_EQ(logic.contours(), nullptr);
  EXPECT_EQ(logic.distanceModel(), nullptr);
  EXPECT_TRUE(scene->nodesOfType<ModelNode>().empty());
  EXPECT_EQ(scene->nodesOfType<SegmentationNode>().size(), 2u);
  EXPECT_TRUE(seg->displayNode()->visible());
  EXPECT_TRUE(ref->displayNode()->visible());
}

TEST_F(Review, LabelMapReferenceWithALabelPicker) {
  // Label 5 = the true ball, label 9 = something else.
  auto labels = ball({0, 0, 0}, 12, 5, VTK_SHORT);
  auto other = ball({-20, -20, 0}, 5, 9, VTK_SHORT);
  auto* lp = static_cast<short*>(labels->GetScalarPointer());
  const auto* op = static_cast<const short*>(other->GetScalarPointer());
  for (vtkIdType i = 0; i < labels->GetNumberOfPoints(); ++i)
    if (op[i]) lp[i] = op[i];
  auto* map = scene->addNew<VolumeNode>("Organs");
  map->setImageData(labels, grid());
  EXPECT_EQ(ReviewLogic::labelValues(*map), (std::vector<int>{5, 9}));

  ReviewLogic::Inputs in{seg->id(), segId, map->id(), {}, 5};
  const ReviewLogic::Result five = ReviewLogic::compute(logic.prepare(in));
  const ReviewLogic::Result truth = ReviewLogic::compute(logic.prepare(inputs()));
  EXPECT_DOUBLE_EQ(five.metrics.voe, truth.metrics.voe);
  in.referenceLabel = 0; // any nonzero: the other organ counts too
  EXPECT_GT(ReviewLogic::compute(logic.prepare(in)).metrics.voe, truth.metrics.voe);
  in.referenceLabel = 3;
  try {
    logic.prepare(in);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}

TEST_F(Review, BadInputsAreNamed) {
  auto* other = scene->addNew<SegmentationNode>("Coarse");
  const int dims[3] = {30, 30, 20};
  ImageGeometry g = grid();
  g.spacing = {2, 2, 3};
  other->setGrid(dims, g);
  std::string id = other->addSegment("Liver", {1, 0, 0});
  other->setSegmentMask(id, [&] {
    auto m = other->segmentMask(id);
    static_cast<unsigned char*>(m->GetScalarPointer())[5000] = 1;
    return m;
  }());
  EXPECT_THROW(logic.prepare({seg->id(), segId, other->id(), id, 0}), std::invalid_argument);
  EXPECT_THROW(logic.prepare({seg->id(), segId, seg->id(), segId, 0}), std::invalid_argument);
  EXPECT_THROW(logic.prepare({seg->id(), "nope", ref->id(), refId, 0}), std::invalid_argument);
  EXPECT_THROW(logic.prepare({"", segId, ref->id(), refId, 0}), std::invalid_argument);
}
