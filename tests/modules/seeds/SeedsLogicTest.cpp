// Seeds module logic, headless: seed lists, undoable add/move/delete/drag,
// the segmentation's seed check, .mrk.json round trip.
#include <fstream>

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include "SeedsLogic.h"
#include "TestData.h"
#include "io/IOCommon.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"

using namespace hepatica;

namespace {

// A 40x40x10 CT (1 x 1 x 2 mm, origin (-20, -20, 0)): air, with a 100 HU
// "liver" block at x, y in [5, 25) voxels.
VolumeNode* addCT(Scene* scene) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(40, 40, 10);
  image->AllocateScalars(VTK_SHORT, 1);
  auto* s = static_cast<short*>(image->GetScalarPointer());
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) s[(z * 40 + y) * 40 + x] = (x >= 5 && x < 25 && y >= 5 && y < 25) ? 100 : -1000;
  ImageGeometry g;
  g.origin = {-20, -20, 0};
  g.spacing = {1, 1, 2};
  auto* ct = scene->addNew<VolumeNode>("CT");
  ct->setImageData(image, g);
  ct->ensureDisplayNode();
  return ct;
}

// LPS of voxel (i, j, k) of addCT's grid.
Vec3 at(int i, int j, int k) { return {-20.0 + i, -20.0 + j, 2.0 * k}; }

struct SeedsLogicTest : ::testing::Test {
  vtkNew<Scene> scene;
  SeedsLogic logic{scene};
  VolumeNode* ct = addCT(scene);
};

} // namespace

TEST_F(SeedsLogicTest, NewSeedListIsAMarkedPointListOfTheCT) {
  const size_t steps = scene->undoStack().size();
  MarkupsNode* seeds = logic.createSeedList(ct);
  ASSERT_NE(seeds, nullptr);
  EXPECT_EQ(seeds->type(), MarkupsNode::Type::PointList);
  EXPECT_EQ(seeds->name(), "Seeds");
  EXPECT_EQ(seeds->attribute(SeedsLogic::kSeedsAttribute), "true");
  EXPECT_EQ(seeds->referencedNode(role::ReferenceVolume), ct);
  ASSERT_NE(seeds->displayNode(), nullptr);
  EXPECT_TRUE(SeedsLogic::isSeedList(seeds));
  EXPECT_EQ(logic.seedLists(ct), std::vector<MarkupsNode*>{seeds});
  EXPECT_EQ(scene->undoStack().size(), steps + 1); // one step
  EXPECT_EQ(logic.createSeedList(ct)->name(), "Seeds_1");

  // Other markups are not seeds; the demo case's convention (a point list
  // referencing its CT) is.
  auto* curve = scene->addNew<MarkupsNode>("Curve");
  curve->setType(MarkupsNode::Type::OpenCurve);
  curve->setReference(role::ReferenceVolume, ct->id());
  EXPECT_FALSE(SeedsLogic::isSeedList(curve));
  auto* plain = scene->addNew<MarkupsNode>("Points");
  EXPECT_FALSE(SeedsLogic::isSeedList(plain));
  plain->setReference(role::ReferenceVolume, ct->id());
  EXPECT_TRUE(SeedsLogic::isSeedList(plain));
  EXPECT_FALSE(logic.adopt(curve, ct));

  scene->undoStack().undo();
  scene->undoStack().undo();
  EXPECT_TRUE(logic.seedLists().size() == 1 && logic.seedLists().front() == plain);
}

TEST_F(SeedsLogicTest, AddMoveDeleteAreUndoableSteps) {
  MarkupsNode* seeds = logic.createSeedList(ct);
  UndoStack& undo = scene->undoStack();
  const size_t base = undo.size();
  EXPECT_EQ(logic.addSeed(seeds, at(10, 10, 5)), 0);
  EXPECT_EQ(logic.addSeed(seeds, at(20, 20, 5)), 1);
  EXPECT_EQ(seeds->point(1).label, "seed-2");
  EXPECT_TRUE(logic.moveSeed(seeds, 0, at(12, 11, 4)));
  EXPECT_FALSE(logic.moveSeed(seeds, 0, at(12, 11, 4))); // no change, no step
  EXPECT_EQ(logic.removeSeeds(seeds, {1}), 1);
  EXPECT_EQ(undo.size(), base + 4);
  ASSERT_EQ(seeds->pointCount(), 1);

  undo.undo(); // delete
  ASSERT_EQ(seeds->pointCount(), 2);
  EXPECT_EQ(seeds->point(1).position, at(20, 20, 5));
  undo.undo(); // move
  EXPECT_EQ(seeds->point(0).position, at(10, 10, 5));
  undo.redo();
  EXPECT_EQ(seeds->point(0).position, at(12, 11, 4));
  undo.undo();
  undo.undo();
  undo.undo();
  EXPECT_EQ(seeds->pointCount(), 0);

  seeds->setLocked(true);
  EXPECT_EQ(logic.addSeed(seeds, at(10, 10, 5)), -1);
  EXPECT_EQ(logic.addSeed(nullptr, at(10, 10, 5)), -1);
}

TEST_F(SeedsLogicTest, ADragIsOneUndoStep) {
  MarkupsNode* seeds = logic.createSeedList(ct);
  logic.addSeed(seeds, at(10, 10, 5));
  UndoStack& undo = scene->undoStack();
  const size_t base = undo.size();
  ASSERT_TRUE(logic.beginDrag(seeds, 0));
  EXPECT_TRUE(logic.dragging());
  for (int i = 11; i <= 15; ++i) logic.dragTo(at(i, 10, 5));
  EXPECT_EQ(seeds->point(0).position, at(15, 10, 5)); // follows the mouse
  EXPECT_TRUE(logic.endDrag());
  EXPECT_FALSE(logic.dragging());
  EXPECT_EQ(undo.size(), base + 1);
  EXPECT_EQ(seeds->point(0).position, at(15, 10, 5));
  undo.undo();
  EXPECT_EQ(seeds->point(0).position, at(10, 10, 5));
  undo.redo();
  EXPECT_EQ(seeds->point(0).position, at(15, 10, 5));

  // A press without a move leaves no step; locked points do not drag.
  ASSERT_TRUE(logic.beginDrag(seeds, 0));
  EXPECT_FALSE(logic.endDrag());
  EXPECT_EQ(undo.size(), base + 1);
  seeds->setPointLocked(0, true);
  EXPECT_FALSE(logic.beginDrag(seeds, 0));
  EXPECT_FALSE(logic.beginDrag(seeds, 3));
}

TEST_F(SeedsLogicTest, CheckFlagsSeedsTheSegmentationRefuses) {
  MarkupsNode* seeds = logic.createSeedList(ct);
  logic.addSeed(seeds, at(15, 15, 5));   // in the liver block
  logic.addSeed(seeds, at(35, 35, 5));   // air
  logic.addSeed(seeds, {100, 0, 0});     // outside the grid
  const auto params = LiverSegmentationParameters::best();
  const std::vector<SeedCheck> c = SeedsLogic::check(*seeds, *ct, params);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_TRUE(c[0].ok());
  EXPECT_DOUBLE_EQ(c[0].meanHU, 100);
  EXPECT_EQ(c[0].voxel, (std::array<int, 3>{15, 15, 5}));
  EXPECT_EQ(c[1].status, SeedCheck::Status::OutsideLiverRange);
  EXPECT_DOUBLE_EQ(c[1].meanHU, -1000);
  EXPECT_NE(c[1].message.find("-1000 HU"), std::string::npos) << c[1].message;
  EXPECT_EQ(c[2].status, SeedCheck::Status::OutsideVolume);
  EXPECT_NE(c[2].message.find("seed 3"), std::string::npos) << c[2].message;
  EXPECT_NE(c[2].message.find("outside the volume"), std::string::npos);
  // Half inside the block: the 9x9 mean decides, as in the pipeline.
  const SeedCheck border = checkSeed(*ct, 0, at(24, 15, 5), params);
  EXPECT_EQ(border.status, SeedCheck::Status::OutsideLiverRange);

  // The very message segmentLiver fails with.
  for (int i : {1, 2}) {
    try {
      segmentLiver(*ct, std::vector<Vec3>{seeds->point(0).position, seeds->point(i).position}, params);
      ADD_FAILURE() << "segmentLiver accepted seed " << i + 1;
    } catch (const std::invalid_argument& e) {
      const std::string expected = checkSeed(*ct, 1, seeds->point(i).position, params).message;
      EXPECT_EQ(std::string(e.what()), expected);
    }
  }
  const std::string text = SeedsLogic::problems(*seeds, *ct, params);
  EXPECT_EQ(text, c[1].message + "\n" + c[2].message);
}

TEST_F(SeedsLogicTest, SavedSeedsLoadBackAsSeedLists) {
  MarkupsNode* seeds = logic.createSeedList(ct);
  logic.addSeed(seeds, at(10, 11, 3));
  logic.addSeed(seeds, at(20, 21, 6));
  const std::string path = (test::tempDir("seeds-logic") / "seeds.mrk.json").string();
  SeedsLogic::save(seeds, path);

  vtkNew<Scene> other;
  SeedsLogic otherLogic(other);
  VolumeNode* otherCT = addCT(other);
  const size_t steps = other->undoStack().size();
  std::vector<MarkupsNode*> loaded = otherLogic.load(path, otherCT);
  ASSERT_EQ(loaded.size(), 1u);
  EXPECT_EQ(other->undoStack().size(), steps + 1);
  MarkupsNode* back = loaded.front();
  EXPECT_TRUE(SeedsLogic::isSeedList(back));
  EXPECT_EQ(back->referencedNode(role::ReferenceVolume), otherCT);
  ASSERT_EQ(back->pointCount(), 2);
  for (int i = 0; i < 2; ++i)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(back->point(i).position[a], seeds->point(i).position[a], 1e-9);
  EXPECT_NE(back->displayNode(), nullptr);

  // A broken file: a clear error naming it, the scene unchanged.
  const std::string bad = (test::tempDir("seeds-logic") / "broken.mrk.json").string();
  std::ofstream(bad) << "{ not json";
  const size_t nodes = other->nodeCount();
  try {
    otherLogic.load(bad, otherCT);
    ADD_FAILURE() << "no error";
  } catch (const io::IOError& e) {
    EXPECT_EQ(e.path, bad);
  }
  EXPECT_EQ(other->nodeCount(), nodes);
  EXPECT_EQ(other->undoStack().size(), steps + 1);
}

TEST_F(SeedsLogicTest, SeedsUnderATransformAreStoredInTheListsCoordinatesAndCheckedWhereTheyAreShown) {
  // The list is shifted 30 mm along L: a seed shown (world) inside the liver
  // block is stored 30 mm further right, and the checks and the
  // segmentation still look inside the block.
  MarkupsNode* seeds = logic.createSeedList(ct);
  auto* shift = scene->addNew<TransformNode>("shift");
  vtkNew<vtkMatrix4x4> m;
  m->SetElement(0, 3, 30.0);
  shift->setMatrixToParent(m);
  seeds->setReference(role::Transform, shift->id());
  auto minus30 = [](Vec3 p) { return Vec3{p[0] - 30, p[1], p[2]}; };
  ASSERT_EQ(logic.addSeed(seeds, at(10, 10, 5)), 0);
  EXPECT_EQ(seeds->point(0).position, minus30(at(10, 10, 5)));
  EXPECT_EQ(nodePointToWorld(seeds, seeds->point(0).position), at(10, 10, 5));
  EXPECT_EQ(SeedsLogic::positionInVolume(*seeds, 0, *ct), at(10, 10, 5));
  EXPECT_EQ(SeedsLogic::problems(*seeds, *ct, LiverSegmentationParameters::best()), "")
      << "the seed is inside the liver where it is shown";

  ASSERT_TRUE(logic.moveSeed(seeds, 0, at(12, 10, 5)));
  EXPECT_EQ(seeds->point(0).position, minus30(at(12, 10, 5)));
  ASSERT_TRUE(logic.beginDrag(seeds, 0));
  logic.dragTo(at(15, 12, 5));
  EXPECT_EQ(seeds->point(0).position, minus30(at(15, 12, 5)));
  ASSERT_TRUE(logic.endDrag());
  EXPECT_EQ(seeds->point(0).position, minus30(at(15, 12, 5)));
  scene->undoStack().undo();
  EXPECT_EQ(seeds->point(0).position, minus30(at(12, 10, 5)));

  // The CT under the same transform: the seed is where the list stores it.
  ct->setReference(role::Transform, shift->id());
  EXPECT_EQ(SeedsLogic::positionInVolume(*seeds, 0, *ct), minus30(at(12, 10, 5)));
}
