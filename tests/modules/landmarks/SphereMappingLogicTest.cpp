#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>

#include "DemoLivers.h"
#include "LandmarksLogic.h"
#include "SphereMappingLogic.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"

namespace hepatica {
namespace {

// Source: the phantom liver with proposed-and-accepted landmarks; target:
// the deformed copy with the same landmarks carried through the deformation.
struct SphereMappingTest : ::testing::Test {
  vtkNew<Scene> scene;
  LandmarksLogic landmarks{scene};
  SphereMappingLogic logic{scene};
  ModelNode *source = nullptr, *target = nullptr;
  MarkupsNode *sourceLm = nullptr, *targetLm = nullptr;

  void SetUp() override {
    source = scene->addNew<ModelNode>("Source liver");
    auto s = vtkSmartPointer<vtkPolyData>::New();
    s->DeepCopy(test::demoLiver().surface);
    source->setPolyData(s);
    target = scene->addNew<ModelNode>("Target liver");
    target->setPolyData(test::deformedCopy(s));
    const LandmarkTemplate& t = *landmarks.findTemplate("hepatectomy-11");
    sourceLm = landmarks.createLandmarks(source, t);
    targetLm = landmarks.createLandmarks(target, t);
    landmarks.propose(sourceLm);
    landmarks.confirmAll(sourceLm);
    for (int i = 0; i < sourceLm->pointCount(); ++i)
      landmarks.place(targetLm, i, test::deformLiver(sourceLm->point(i).position));
  }
  SphereMappingParameters params() const {
    SphereMappingParameters p;
    p.sourceModelID = source->id();
    p.targetModelID = target->id();
    p.sourceLandmarksID = sourceLm->id();
    p.targetLandmarksID = targetLm->id();
    return p;
  }
};

TEST_F(SphereMappingTest, RunAddsSpheresWithDistortionAndTheRegisteredSourceWithDistances) {
  SphereMappingResult r;
  SphereMappingParameters p = params();
  p.display = MappingDisplay::SideBySide;
  const SphereMappingNodes ids = logic.run(p, &r);
  auto* s1 = ModelNode::SafeDownCast(scene->nodeByID(ids.sourceSphereID));
  auto* s2 = ModelNode::SafeDownCast(scene->nodeByID(ids.targetSphereID));
  auto* reg = ModelNode::SafeDownCast(scene->nodeByID(ids.registeredID));
  ASSERT_TRUE(s1 && s2 && reg);
  const vtkIdType n = source->polyData()->GetNumberOfPoints();
  for (ModelNode* s : {s1, s2}) {
    vtkDataArray* a = s->polyData()->GetPointData()->GetArray("AngleDistortionVertex");
    ASSERT_TRUE(a);
    EXPECT_EQ(a->GetNumberOfTuples(), n);
    EXPECT_EQ(s->modelDisplay()->activeScalars(), "AngleDistortionVertex");
    double p[3];
    s->polyData()->GetPoint(7, p);
    EXPECT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1.0, 1e-6) << "unit sphere data, placed by a transform";
    EXPECT_FALSE(s->referenceID(role::Transform).empty());
  }
  ASSERT_TRUE(reg->polyData()->GetPointData()->GetArray("DistanceToTarget"));
  EXPECT_EQ(reg->modelDisplay()->activeScalars(), "DistanceToTarget");
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(r.targetQuality.flippedTriangles, 0);
  EXPECT_LT(r.after.mean, r.before.mean);
  EXPECT_EQ(r.labels.size(), 11u);
  EXPECT_GT(r.sourceQuality.angleDistortionMean, 0.0);
  EXPECT_LT(r.distanceMean, 1.0) << "registered vertices lie on the target surface";
  // The deformation is known: registered landmark vertices land near the target landmarks.
  double worst = 0;
  for (int i = 0; i < sourceLm->pointCount(); ++i) {
    Vec3 p = sourceLm->point(i).position;
    const vtkIdType v = source->polyData()->FindPoint(p.data());
    double q[3];
    reg->polyData()->GetPoint(v, q);
    const Vec3& t = targetLm->point(i).position;
    worst = std::max(worst, std::sqrt((q[0] - t[0]) * (q[0] - t[0]) + (q[1] - t[1]) * (q[1] - t[1]) + (q[2] - t[2]) * (q[2] - t[2])));
  }
  std::cout << "[ mapping ] worst landmark error after registration: " << worst << " mm\n";
  EXPECT_LT(worst, 1.0);
  // Every vertex: the true correspondence is the deformation itself.
  double sum = 0;
  for (vtkIdType v = 0; v < n; ++v) {
    Vec3 p, q;
    source->polyData()->GetPoint(v, p.data());
    reg->polyData()->GetPoint(v, q.data());
    const Vec3 t = test::deformLiver(p);
    sum += std::sqrt((q[0] - t[0]) * (q[0] - t[0]) + (q[1] - t[1]) * (q[1] - t[1]) + (q[2] - t[2]) * (q[2] - t[2]));
  }
  std::cout << "[ mapping ] mean correspondence error: " << sum / n << " mm\n";
  EXPECT_LT(sum / n, 10.0);
  auto* sphereLm = MarkupsNode::SafeDownCast(scene->nodeByID(ids.sourceSphereLandmarksID));
  ASSERT_TRUE(sphereLm);
  EXPECT_EQ(sphereLm->pointCount(), 11);
  // Sphere landmarks are stored on the unit sphere, under the sphere's placement transform.
  EXPECT_EQ(sphereLm->referenceID(role::Transform), s1->referenceID(role::Transform));
  for (int i = 0; i < sphereLm->pointCount(); ++i) {
    const Vec3& q = sphereLm->point(i).position;
    EXPECT_NEAR(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]), 1.0, 1e-6) << i;
  }
  EXPECT_FALSE(SphereMappingLogic::reportRows(r).empty());
}

TEST_F(SphereMappingTest, SeparateViewsShowEachSphereInItsOwn3DViewWithoutTransforms) {
  const SphereMappingNodes ids = logic.run(params()); // the default display
  auto* s1 = ModelNode::SafeDownCast(scene->nodeByID(ids.sourceSphereID));
  auto* s2 = ModelNode::SafeDownCast(scene->nodeByID(ids.targetSphereID));
  auto* l1 = MarkupsNode::SafeDownCast(scene->nodeByID(ids.sourceSphereLandmarksID));
  auto* l2 = MarkupsNode::SafeDownCast(scene->nodeByID(ids.targetSphereLandmarksID));
  auto* reg = ModelNode::SafeDownCast(scene->nodeByID(ids.registeredID));
  ASSERT_TRUE(s1 && s2 && l1 && l2 && reg);
  for (Node* n : std::initializer_list<Node*>{s1, s2, l1, l2, reg})
    EXPECT_TRUE(n->referenceID(role::Transform).empty()) << n->name();
  auto views = [](DisplayableNode* n) {
    return n->displayNode() ? n->displayNode()->viewNames() : std::set<std::string>{"(no display node)"};
  };
  EXPECT_EQ(views(s1), std::set<std::string>{"3d"});
  EXPECT_EQ(views(l1), std::set<std::string>{"3d"}) << "landmarks follow their sphere";
  EXPECT_EQ(views(s2), std::set<std::string>{"3d2"});
  EXPECT_EQ(views(l2), std::set<std::string>{"3d2"});
  const std::set<std::string> slices{"axial", "sagittal", "coronal"};
  EXPECT_EQ(views(source), slices) << "the livers leave the 3D views to the spheres";
  EXPECT_EQ(views(sourceLm), slices);
  EXPECT_EQ(views(target), slices);
  EXPECT_EQ(views(reg), slices);
  EXPECT_LT(MarkupsDisplayNode::SafeDownCast(l2->displayNode())->glyphSize(), 0.2)
      << "glyphs sized for a unit sphere, not 4 mm ones that hide it";
  for (int i = 0; i < l2->pointCount(); ++i) {
    const Vec3& q = l2->point(i).position;
    EXPECT_NEAR(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]), 1.0, 1e-6);
  }

  // A sphere beside a liver: the source sphere left, the target liver right.
  const size_t steps = scene->undoStack().size();
  logic.showInViews(ids, MappingShown::SourceSphere, MappingShown::TargetLiver);
  EXPECT_EQ(scene->undoStack().size(), steps + 1);
  EXPECT_EQ(views(s1), std::set<std::string>{"3d"});
  EXPECT_FALSE(s2->displayNode()->visible()) << "a sphere shown nowhere is hidden";
  EXPECT_EQ(views(target), (std::set<std::string>{"axial", "sagittal", "coronal", "3d2"}));
  EXPECT_EQ(views(targetLm), views(target));
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_TRUE(s2->displayNode()->visible());
  EXPECT_EQ(views(target), slices);
  // Undoing the run gives the livers their views back.
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_FALSE(source->displayNode()) << "the run gave it its display node";
  EXPECT_FALSE(target->displayNode());
  EXPECT_FALSE(scene->nodeByID(ids.sourceSphereID));
}

TEST_F(SphereMappingTest, LandmarkSubsetIsUsed) {
  auto p = params();
  p.subset = "1, 2,3,4,10";
  SphereMappingResult r;
  logic.run(p, &r);
  EXPECT_EQ(r.labels, (std::vector<std::string>{"1", "2", "3", "4", "10"}));
  EXPECT_EQ(r.flippedTriangles, 0);
}

TEST_F(SphereMappingTest, BadInputsAreRefusedWithTheReasonAndChangeNothing) {
  const size_t before = scene->nodes().size();
  auto p = params();
  p.targetModelID = p.sourceModelID;
  EXPECT_THROW(logic.gather(p), std::invalid_argument);
  p = params();
  p.targetLandmarksID.clear();
  EXPECT_THROW(logic.gather(p), std::invalid_argument);
  p = params();
  p.subset = "1,2,nope";
  EXPECT_THROW(logic.gather(p), std::invalid_argument);
  landmarks.unplace(targetLm, 0);
  EXPECT_THROW(logic.gather(params()), std::invalid_argument) << "label 1 now on the source side only";

  vtkNew<vtkSphereSource> open;
  open->SetEndTheta(300); // a sphere with a slit: not closed
  open->Update();
  auto* bad = scene->addNew<ModelNode>("Open");
  bad->setPolyData(open->GetOutput());
  p = params();
  p.targetModelID = bad->id();
  try {
    logic.gather(p);
    ADD_FAILURE() << "open mesh accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Surface module"), std::string::npos) << e.what();
  }
  EXPECT_EQ(scene->nodes().size(), before + 1); // only the test's own "Open" model
}

TEST_F(SphereMappingTest, CancelledComputationLeavesTheSceneUnchanged) {
  const size_t before = scene->nodes().size();
  const SphereMappingInput in = logic.gather(params());
  int calls = 0;
  Progress* self = nullptr;
  Progress progress([&](double, const std::string&) {
    if (++calls >= 3) self->cancel();
  });
  self = &progress;
  EXPECT_THROW(SphereMappingLogic::compute(in, progress), Cancelled);
  EXPECT_EQ(scene->nodes().size(), before);
}

} // namespace
} // namespace hepatica
