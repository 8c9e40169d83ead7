// Surface module logic: models and segments made into closed genus-0
// surfaces on scene nodes, refusals that say what to do next, and a scene
// left as it was after a failure or a cancel.
#include <cstdint>

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "SurfaceLogic.h"
#include "core/mesh/SurfaceShapes.h"
#include "mesh/MeshTopology.h"
#include "scene/DisplayNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"

namespace hepatica {
namespace {

// A sphere with the defects of a raw export: a hole, a duplicate face and a
// small loose piece.
vtkSmartPointer<vtkPolyData> defectiveSphere() {
  TriangleSoup s = soupFromPolyData(test::sphere(30, 48, 24));
  s.triangles.resize(s.triangles.size() - 12);
  s.triangles.push_back(s.triangles.front());
  const double c[3] = {80, 0, 0};
  const TriangleSoup piece = soupFromPolyData(test::sphere(2, 8, 6, c));
  const auto offset = std::int64_t(s.points.size());
  s.points.insert(s.points.end(), piece.points.begin(), piece.points.end());
  for (auto t : piece.triangles) s.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return test::fromSoup(s);
}

struct SurfaceLogicTest : ::testing::Test {
  vtkNew<Scene> scene;
  SurfaceLogic logic{scene};

  ModelNode* addModel(const std::string& name, vtkPolyData* poly) {
    auto* m = scene->addNew<ModelNode>(name);
    m->setPolyData(poly);
    m->ensureDisplayNode()->setColor({0.2, 0.4, 0.6});
    return m;
  }
  // A ball of radius 12 voxels in a 40^3 grid of 1.5 mm voxels.
  SegmentationNode* addBallSegmentation(std::string* segmentID) {
    auto* seg = scene->addNew<SegmentationNode>("Segmentation");
    const int dims[3] = {40, 40, 40};
    ImageGeometry g;
    g.spacing = {1.5, 1.5, 1.5};
    g.origin = {-30, -30, -30};
    seg->setGrid(dims, g);
    seg->addSegment("spleen", {0.1, 0.9, 0.1});
    *segmentID = seg->addSegment("liver", {0.7, 0.3, 0.2});
    auto mask = vtkSmartPointer<vtkImageData>::New();
    mask->SetDimensions(dims[0], dims[1], dims[2]);
    mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    auto* v = static_cast<std::uint8_t*>(mask->GetScalarPointer());
    for (int k = 0; k < 40; ++k)
      for (int j = 0; j < 40; ++j)
        for (int i = 0; i < 40; ++i)
          v[(k * 40 + j) * 40 + i] = (i - 20) * (i - 20) + (j - 20) * (j - 20) + (k - 20) * (k - 20) <= 144;
    seg->setSegmentMask(*segmentID, mask);
    return seg;
  }
};

TEST_F(SurfaceLogicTest, DefectiveModelBecomesAClosedGenusZeroModelAndTheInputIsOnlyHidden) {
  ModelNode* input = addModel("Raw liver", defectiveSphere());
  const vtkIdType inputPoints = input->polyData()->GetNumberOfPoints();
  SurfaceParameters p;
  p.inputID = input->id();
  p.targetVertices = 3000;
  SurfaceResult r;
  const std::string id = logic.run(p, &r);
  auto* out = ModelNode::SafeDownCast(scene->nodeByID(id));
  ASSERT_TRUE(out);
  EXPECT_EQ(out->name(), "Raw liver prepared");
  EXPECT_EQ(out->attribute("surface.preparedFrom"), "Raw liver");
  const MeshTopology t = analyzeTopology(out->polyData());
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 0);
  EXPECT_EQ(t.components, 1);
  EXPECT_NEAR(double(t.vertices), 3000.0, 150.0);
  EXPECT_EQ(r.preparation.repair.holesClosed, 1u);
  EXPECT_EQ(r.preparation.repair.componentsBefore, 2u);
  EXPECT_EQ(out->displayNode()->color(), (Color{0.2, 0.4, 0.6}));
  EXPECT_FALSE(input->displayNode()->visible());
  EXPECT_EQ(input->polyData()->GetNumberOfPoints(), inputPoints) << "the input mesh is not changed";
  bool holeRow = false;
  for (const auto& [name, value] : SurfaceLogic::reportRows(r)) holeRow |= value == "1 hole closed of 1";
  EXPECT_TRUE(holeRow);

  // One undo step: the prepared model goes, the input is shown again.
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_FALSE(scene->nodeByID(id));
  EXPECT_TRUE(input->displayNode()->visible());
}

TEST_F(SurfaceLogicTest, SegmentBecomesASurfaceInItsColourUnderTheSegmentationsTransform) {
  std::string liver;
  SegmentationNode* seg = addBallSegmentation(&liver);
  auto* transform = scene->addNew<TransformNode>("Shift");
  seg->setReference(role::Transform, transform->id());
  SurfaceParameters p;
  p.inputID = seg->id();
  p.segmentID = liver;
  p.targetVertices = 2000;
  SurfaceResult r;
  auto* out = ModelNode::SafeDownCast(scene->nodeByID(logic.run(p, &r)));
  ASSERT_TRUE(out);
  EXPECT_TRUE(r.fromLabel);
  EXPECT_EQ(out->name(), "Segmentation liver prepared");
  EXPECT_EQ(out->displayNode()->color(), (Color{0.7, 0.3, 0.2}));
  EXPECT_EQ(out->referenceID(role::Transform), transform->id());
  const MeshTopology t = analyzeTopology(out->polyData());
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 0);
  // Ball of radius 18 mm: 24.4 mL; the voxel surface is within a few percent.
  EXPECT_NEAR(r.preparation.volume / 1000.0, 4.0 / 3.0 * M_PI * 18 * 18 * 18 / 1000.0, 1.5);
  double b[6];
  out->polyData()->GetBounds(b);
  EXPECT_NEAR(b[1] - b[0], 36.0, 3.0) << "in LPS mm, placed by the segmentation's geometry";
  EXPECT_NEAR(0.5 * (b[0] + b[1]), 0.0, 1.0);
}

TEST_F(SurfaceLogicTest, EmptySegmentIsRefusedByName) {
  std::string liver;
  SegmentationNode* seg = addBallSegmentation(&liver);
  SurfaceParameters p;
  p.inputID = seg->id();
  p.segmentID = seg->segmentByName("spleen")->id;
  try {
    logic.gather(p);
    FAIL() << "an empty segment was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}

TEST_F(SurfaceLogicTest, TorusIsRefusedWithTheReasonAndWhatToDoAndTheSceneIsUnchanged) {
  ModelNode* torus = addModel("Torus", test::torus());
  const size_t nodes = scene->nodes().size();
  const size_t steps = scene->undoStack().size();
  SurfaceParameters p;
  p.inputID = torus->id();
  try {
    logic.run(p);
    FAIL() << "a genus-1 surface was prepared";
  } catch (const MeshRepairRefused& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("Torus: ", 0), 0u) << m;
    EXPECT_NE(m.find("genus 1"), std::string::npos) << m;
    EXPECT_NE(m.find("segmentation"), std::string::npos) << "suggests what to do: " << m;
  }
  EXPECT_EQ(scene->nodes().size(), nodes);
  EXPECT_EQ(scene->undoStack().size(), steps);
  EXPECT_TRUE(torus->displayNode()->visible());
}

TEST_F(SurfaceLogicTest, WithoutRepairADefectiveModelIsRefusedWithTheDefectsAndTheRepairSuggested) {
  ModelNode* input = addModel("Raw liver", defectiveSphere());
  SurfaceParameters p;
  p.inputID = input->id();
  p.repair = false;
  try {
    logic.run(p);
    FAIL() << "a defective mesh was accepted without repair";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("boundary edges"), std::string::npos) << m;
    EXPECT_NE(m.find("tick 'Repair defects'"), std::string::npos) << m;
  }
  const auto defects = logic.check(p);
  EXPECT_GE(defects.size(), 2u) << "the hole and the second component";
  ModelNode* clean = addModel("Sphere", test::sphere(20, 32, 16));
  p.inputID = clean->id();
  EXPECT_TRUE(logic.check(p).empty());
}

TEST_F(SurfaceLogicTest, CancelledRunLeavesTheSceneUnchanged) {
  ModelNode* input = addModel("Raw liver", defectiveSphere());
  const size_t nodes = scene->nodes().size();
  SurfaceParameters p;
  p.inputID = input->id();
  const SurfaceInput in = logic.gather(p);
  Progress progress;
  progress.cancel();
  EXPECT_THROW(SurfaceLogic::compute(in, progress), Cancelled);
  EXPECT_EQ(scene->nodes().size(), nodes);
  EXPECT_TRUE(input->displayNode()->visible());
}

TEST_F(SurfaceLogicTest, BadParametersAndMissingInputAreRefused) {
  ModelNode* input = addModel("Sphere", test::sphere());
  SurfaceParameters p;
  EXPECT_THROW(logic.gather(p), std::invalid_argument) << "nothing selected";
  p.inputID = input->id();
  p.targetVertices = 50;
  EXPECT_THROW(logic.gather(p), std::invalid_argument);
  p.targetVertices = 0;
  p.targetEdgeLength = -1;
  EXPECT_THROW(logic.gather(p), std::invalid_argument);
  p.targetEdgeLength = 0;
  SurfaceResult r;
  auto* out = ModelNode::SafeDownCast(scene->nodeByID(logic.run(p, &r)));
  ASSERT_TRUE(out);
  EXPECT_FALSE(r.preparation.remeshed) << "0 vertices keeps the resolution";
  EXPECT_EQ(out->polyData()->GetNumberOfPoints(), input->polyData()->GetNumberOfPoints());
}

} // namespace
} // namespace hepatica
