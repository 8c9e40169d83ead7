#include <gtest/gtest.h>
#include <cmath>
#include <tuple>

#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "DemoLivers.h"
#include "LandmarksLogic.h"
#include "TestData.h"
#include "io/IOCommon.h"
#include "io/ModelIO.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"
#include <vtkMatrix4x4.h>
#include "io/SceneBundle.h"

namespace hepatica {
namespace {

struct LandmarksLogicTest : ::testing::Test {
  vtkNew<Scene> scene;
  LandmarksLogic logic{scene};
  ModelNode* liver = nullptr;
  void SetUp() override {
    liver = scene->addNew<ModelNode>("Liver");
    auto copy = vtkSmartPointer<vtkPolyData>::New();
    copy->DeepCopy(test::demoLiver().surface);
    liver->setPolyData(copy);
  }
  MarkupsNode* create(const std::string& id = "shape-model-11") {
    return logic.createLandmarks(liver, *logic.findTemplate(id));
  }
  /// Shows the liver 40 mm to the patient's left and 10 mm up.
  TransformNode* shiftLiver() {
    auto* shift = scene->addNew<TransformNode>("shift");
    vtkNew<vtkMatrix4x4> m;
    m->SetElement(0, 3, 40);
    m->SetElement(2, 3, 10);
    shift->setMatrixToParent(m);
    liver->setReference(role::Transform, shift->id());
    return shift;
  }
};

TEST_F(LandmarksLogicTest, CreatesOneUnplacedPointPerTemplateLandmarkForTheModel) {
  MarkupsNode* node = create();
  ASSERT_TRUE(node);
  EXPECT_EQ(node->pointCount(), 11);
  EXPECT_EQ(logic.modelOf(node), liver);
  EXPECT_EQ(logic.landmarksOf(liver), std::vector<MarkupsNode*>{node});
  EXPECT_EQ(logic.templateOf(node)->id, "shape-model-11");
  EXPECT_EQ(nextUnplaced(*node), 0);
  EXPECT_FALSE(logic.createLandmarks(nullptr, *logic.findTemplate("shape-model-11")));
}

TEST_F(LandmarksLogicTest, PlaceNextSnapsToTheSurfaceAndIsUndoable) {
  MarkupsNode* node = create();
  double b[6];
  liver->polyData()->GetBounds(b);
  const Vec3 outside{b[1] + 20, 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
  EXPECT_EQ(logic.placeNext(node, outside), 0);
  const auto bound = surfaceBinding(*node, 0);
  ASSERT_TRUE(bound);
  EXPECT_LT(logic.surfaceOf(liver)->closest(node->point(0).position).distance, 1e-6);
  EXPECT_LT(bindingResidual(*node, liver->polyData()), 1e-9);
  EXPECT_EQ(logic.placeNext(node, outside), 1);
  EXPECT_EQ(landmarkState(*node, 1), LandmarkState::Placed);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(landmarkState(*node, 1), LandmarkState::Unplaced);
  EXPECT_EQ(landmarkState(*node, 0), LandmarkState::Placed);
}

TEST_F(LandmarksLogicTest, SkipClearDeleteAndRename) {
  MarkupsNode* node = create();
  EXPECT_TRUE(logic.skip(node, 0));
  EXPECT_FALSE(logic.skip(node, 0)); // already skipped: no step
  EXPECT_EQ(nextUnplaced(*node), 1);
  EXPECT_TRUE(logic.unplace(node, 0));
  EXPECT_EQ(nextUnplaced(*node), 0);
  EXPECT_FALSE(logic.rename(node, 0, "2")) << "labels stay unique";
  EXPECT_FALSE(logic.rename(node, 0, ""));
  EXPECT_TRUE(logic.rename(node, 0, "ridge"));
  EXPECT_EQ(node->point(0).label, "ridge");
  EXPECT_TRUE(logic.remove(node, 10));
  EXPECT_EQ(node->pointCount(), 10);
  node->setLocked(true);
  EXPECT_FALSE(logic.skip(node, 1));
  EXPECT_FALSE(logic.place(node, 1, {0, 0, 0}));
}

TEST_F(LandmarksLogicTest, ProposeFillsUnplacedLandmarksForConfirmation) {
  MarkupsNode* node = create("hepatectomy-11");
  EXPECT_TRUE(logic.skip(node, 4));
  double b[6];
  liver->polyData()->GetBounds(b);
  EXPECT_EQ(logic.placeNext(node, {b[0], b[2], b[4]}), 0);
  EXPECT_EQ(logic.propose(node), 9); // not the placed one, not the skipped one
  EXPECT_EQ(landmarkState(*node, 1), LandmarkState::Proposed);
  EXPECT_EQ(landmarkState(*node, 4), LandmarkState::Skipped);
  EXPECT_TRUE(logic.confirm(node, 1));
  EXPECT_EQ(logic.confirmAll(node), 8);
  EXPECT_EQ(nextUnplaced(*node), -1);
  const auto d = logic.proposalDistances(node);
  ASSERT_EQ(d.size(), 10u); // every placed one; the first was placed by hand
  for (size_t i = 1; i < d.size(); ++i) EXPECT_LT(d[i].distance, 1e-6) << d[i].label;
}

TEST_F(LandmarksLogicTest, PairedWithARotatedCopyBothLiversAreReadInOneFrameAndTheirProposalsCorrespond) {
  // A CT liver (the phantom's moments are not clearly a liver's, so auto
  // reads it in its file's axes however it is turned), and the same liver
  // exported turned by 180 degrees about S (an RAS file read as LPS).
  HEPATICA_REQUIRE_SHARED(path, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj");
  auto lps = vtkSmartPointer<vtkPolyData>::New();
  lps->DeepCopy(io::readModel(path.string())->polyData());
  auto turned = vtkSmartPointer<vtkPolyData>::New();
  turned->DeepCopy(lps);
  vtkPoints* pts = lps->GetPoints();
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) { // the file is RAS: to LPS
    double p[3];
    pts->GetPoint(i, p);
    pts->SetPoint(i, -p[0], -p[1], p[2]);
  }
  liver->setPolyData(lps);
  ModelNode* other = scene->addNew<ModelNode>("Turned liver");
  other->setPolyData(turned);
  MarkupsNode* mine = create("hepatectomy-11");
  MarkupsNode* theirs = logic.createLandmarks(other, *logic.findTemplate("hepatectomy-11"));

  const FrameChoice alone = logic.proposalFrame(mine, ProposalFrame::Auto);
  const FrameChoice turnedAlone = logic.proposalFrame(theirs, ProposalFrame::Auto);
  ASSERT_NE(alone.frame, turnedAlone.frame) << alone.reason << " / " << turnedAlone.reason;
  const FrameChoice a = logic.proposalFrame(mine, ProposalFrame::Auto, other);
  const FrameChoice b = logic.proposalFrame(theirs, ProposalFrame::Auto, liver);
  EXPECT_EQ(a.frame, ProposalFrame::Shape) << a.reason;
  EXPECT_EQ(b.frame, ProposalFrame::Shape) << b.reason;
  EXPECT_EQ(logic.proposalFrame(mine, ProposalFrame::Patient, other).frame, ProposalFrame::Patient);
  EXPECT_EQ(logic.proposalFrame(mine, ProposalFrame::Auto, liver).frame, alone.frame); // paired with itself: alone

  ProposalOptions optA, optB;
  optA.frame = a.frame;
  optB.frame = b.frame;
  const int proposed = logic.propose(mine, optA);
  ASSERT_GT(proposed, 0);
  ASSERT_EQ(logic.propose(theirs, optB), proposed);
  for (int i = 0; i < mine->pointCount(); ++i) {
    if (landmarkState(*mine, i) != LandmarkState::Proposed) continue;
    const Vec3 p = mine->point(i).position, q = theirs->point(i).position;
    EXPECT_LT(std::hypot(-p[0] - q[0], -p[1] - q[1], p[2] - q[2]), 1e-4) << mine->point(i).label;
  }
}

// The surface's highest and lowest vertices (along S).
std::pair<vtkIdType, vtkIdType> highestAndLowest(vtkPolyData* s) {
  vtkIdType top = 0, bottom = 0;
  for (vtkIdType i = 0; i < s->GetNumberOfPoints(); ++i) {
    if (s->GetPoint(i)[2] > s->GetPoint(top)[2]) top = i;
    if (s->GetPoint(i)[2] < s->GetPoint(bottom)[2]) bottom = i;
  }
  return {top, bottom};
}

// Landmarks 3 and 4 at the LHV path's superior and inferior ends.
LandmarkTemplate lhvEnds() {
  LandmarkTemplate ends;
  ends.id = "lhv-ends";
  for (const char* at : {"superior", "inferior"}) {
    LandmarkDefinition d;
    d.label = at == std::string("superior") ? "3" : "4";
    d.fromPath = {{"path", "LHV"}, {"at", at}};
    ends.landmarks.push_back(d);
  }
  return ends;
}

TEST_F(LandmarksLogicTest, LandmarksOnTheResectionPathsComeFromTheModelsPathCurves) {
  logic.addTemplate(lhvEnds());
  MarkupsNode* node = create("lhv-ends");
  vtkPolyData* s = liver->polyData();
  vtkIdType top = 0, bottom = 0;
  std::tie(top, bottom) = highestAndLowest(s);
  auto curve = [&](const std::string& name, vtkIdType a, vtkIdType b) {
    auto* c = scene->addNew<MarkupsNode>(name);
    c->setType(MarkupsNode::Type::OpenCurve);
    c->addPoint({s->GetPoint(a)[0], s->GetPoint(a)[1], s->GetPoint(a)[2]});
    c->addPoint({s->GetPoint(b)[0], s->GetPoint(b)[1], s->GetPoint(b)[2]});
    return c;
  };
  MarkupsNode* other = curve("LHV", 0, 1); // a plan of some other liver
  other->setAttribute("resection.liver", "elsewhere");
  MarkupsNode* mine = curve("LHV", bottom, top);
  mine->setAttribute("resection.liver", liver->id());
  curve("Drawn curve", 0, 1);
  EXPECT_EQ(logic.pathCurvesFor(node), std::vector<MarkupsNode*>{mine});

  EXPECT_TRUE(logic.skip(node, node->pointIndexByLabel("4")));
  EXPECT_EQ(logic.placeOnPaths(node, logic.pathCurvesFor(node)), 1); // 3 only: 4 is skipped
  const int three = node->pointIndexByLabel("3");
  EXPECT_EQ(landmarkState(*node, three), LandmarkState::Proposed);
  const Vec3 p = node->point(three).position;
  EXPECT_LT(std::hypot(p[0] - s->GetPoint(top)[0], p[1] - s->GetPoint(top)[1], p[2] - s->GetPoint(top)[2]), 1e-6);
  EXPECT_EQ(landmarkState(*node, node->pointIndexByLabel("4")), LandmarkState::Skipped);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(landmarkState(*node, three), LandmarkState::Unplaced);
  EXPECT_EQ(logic.placeOnPaths(node, {}), 0);
}

TEST_F(LandmarksLogicTest, SaveAndLoadRebindToTheModel) {
  MarkupsNode* node = create();
  logic.propose(node);
  logic.confirmAll(node);
  const auto dir = test::tempDir("landmarks-logic");
  const std::string file = (dir / "lm.mrk.json").string();
  LandmarksLogic::save(node, file);
  MarkupsNode* back = logic.load(file, liver);
  ASSERT_TRUE(back);
  EXPECT_NE(back, node);
  EXPECT_EQ(back->pointCount(), 11);
  EXPECT_EQ(logic.modelOf(back), liver);
  EXPECT_EQ(logic.templateOf(back)->id, "shape-model-11");
  for (int i = 0; i < 11; ++i) EXPECT_EQ(surfaceBinding(*back, i)->cell, surfaceBinding(*node, i)->cell);
  EXPECT_LT(bindingResidual(*back, liver->polyData()), 1e-9);
  EXPECT_THROW(logic.load((dir / "missing.mrk.json").string(), liver), io::IOError);
}

TEST_F(LandmarksLogicTest, UserTemplatesAreLoadedBesideTheBuiltInOnes) {
  LandmarkTemplate mine = *logic.findTemplate("shape-model-11");
  mine.id = "my-5";
  mine.name = "Five";
  mine.landmarks.resize(5);
  const auto dir = test::tempDir("landmarks-templates");
  saveLandmarkTemplate(mine, (dir / "my.json").string());
  EXPECT_EQ(logic.loadTemplate((dir / "my.json").string()).id, "my-5");
  EXPECT_EQ(logic.templates().size(), builtInLandmarkTemplates().size() + 1);
  logic.loadTemplate((dir / "my.json").string()); // same id: replaced, not added
  EXPECT_EQ(logic.templates().size(), builtInLandmarkTemplates().size() + 1);
  MarkupsNode* node = create("my-5");
  EXPECT_EQ(node->pointCount(), 5);
  EXPECT_EQ(logic.templateOf(node)->name, "Five");
  EXPECT_THROW(logic.loadTemplate((dir / "none.json").string()), io::IOError);
}

} // namespace
} // namespace hepatica

namespace hepatica {
namespace {

TEST_F(LandmarksLogicTest, PathCurvesAreReadInTheModelsFrameWhenTheModelIsUnderATransform) {
  // The model is shown 40 mm to the left and 10 mm up; the plan's curves
  // were drawn in world coordinates (no transform), where the view shows the
  // model's top and bottom. The landmark is stored in the model's frame.
  shiftLiver();
  logic.addTemplate(lhvEnds());
  MarkupsNode* node = create("lhv-ends");
  vtkPolyData* s = liver->polyData();
  vtkIdType top = 0, bottom = 0;
  std::tie(top, bottom) = highestAndLowest(s);
  auto shown = [&](vtkIdType v) { return Vec3{s->GetPoint(v)[0] + 40, s->GetPoint(v)[1], s->GetPoint(v)[2] + 10}; };
  auto* lhv = scene->addNew<MarkupsNode>("LHV");
  lhv->setType(MarkupsNode::Type::OpenCurve);
  lhv->addPoint(shown(bottom));
  lhv->addPoint(shown(top));
  ASSERT_EQ(logic.placeOnPaths(node, {lhv}), 2);
  const Vec3 p = node->point(node->pointIndexByLabel("3")).position, q = node->point(node->pointIndexByLabel("4")).position;
  EXPECT_LT(std::hypot(p[0] - s->GetPoint(top)[0], p[1] - s->GetPoint(top)[1], p[2] - s->GetPoint(top)[2]), 1e-6);
  EXPECT_LT(std::hypot(q[0] - s->GetPoint(bottom)[0], q[1] - s->GetPoint(bottom)[1], q[2] - s->GetPoint(bottom)[2]),
            1e-6);
  EXPECT_LT(bindingResidual(*node, s), 1e-9);
}

TEST_F(LandmarksLogicTest, OnATransformedModelPlacementIsInTheModelsCoordinatesAndSurvivesFiles) {
  // The model is shown 40 mm to the patient's left and 10 mm up: clicks come in world coordinates.
  TransformNode* shift = shiftLiver();
  MarkupsNode* node = create();
  EXPECT_EQ(node->referenceID(role::Transform), shift->id()) << "landmarks are drawn under their model's transform";
  Vec3 vertex;
  liver->polyData()->GetPoint(123, vertex.data());
  const Vec3 clicked{vertex[0] + 40, vertex[1], vertex[2] + 10}; // where the view shows that vertex
  ASSERT_EQ(logic.placeNext(node, clicked), 0);
  const Vec3& stored = node->point(0).position;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(stored[a], vertex[a], 1e-6) << "stored in the model's coordinates";
  EXPECT_LT(bindingResidual(*node, liver->polyData()), 1e-9);

  // .mrk.json keeps the node's own coordinates; the scene bundle keeps the transform too.
  const std::string dir = test::tempDir("landmarks-transformed").string();
  const std::string file = dir + "/lm.mrk.json";
  LandmarksLogic::save(node, file);
  MarkupsNode* loaded = logic.load(file, liver);
  EXPECT_EQ(loaded->referenceID(role::Transform), shift->id());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(loaded->point(0).position[a], vertex[a], 1e-6);
  EXPECT_LT(bindingResidual(*loaded, liver->polyData()), 1e-9) << "nothing re-snapped";
  io::saveScene(*scene, dir + "/scene.hepatica");
  vtkNew<Scene> back;
  io::loadScene(*back, dir + "/scene.hepatica");
  auto* again = MarkupsNode::SafeDownCast(back->nodeByID(node->id()));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->referenceID(role::Transform), shift->id());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(again->point(0).position[a], vertex[a], 1e-6);
}

TEST_F(LandmarksLogicTest, DraggedLandmarksAreReSnappedOtherMarkupsAreNot) {
  MarkupsNode* node = create();
  Vec3 vertex;
  liver->polyData()->GetPoint(10, vertex.data());
  ASSERT_EQ(logic.placeNext(node, vertex), 0);
  double b[6];
  liver->polyData()->GetBounds(b);
  const Vec3 off{b[1] + 15, 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
  EXPECT_TRUE(logic.moveDragged(node, 0, off));
  EXPECT_LT(logic.surfaceOf(liver)->closest(node->point(0).position).distance, 1e-6);
  const Vec3 nearest = logic.surfaceOf(liver)->closest(off).position;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(node->point(0).position[a], nearest[a], 1e-9) << "the surface point nearest the drop";
  EXPECT_LT(bindingResidual(*node, liver->polyData()), 1e-9);
  auto* plain = scene->addNew<MarkupsNode>("plain");
  plain->addPoint({0, 0, 0});
  EXPECT_FALSE(logic.moveDragged(plain, 0, off)) << "the view moves ordinary markups itself";
}

} // namespace
} // namespace hepatica
