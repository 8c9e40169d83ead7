#include <gtest/gtest.h>

#include <vtkNew.h>

#include "MarkupsLogic.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"

using namespace hepatica;

namespace {

struct MarkupsLogicTest : ::testing::Test {
  vtkNew<Scene> scene;
  MarkupsLogic logic{scene};
  UndoStack& undo() { return scene->undoStack(); }
};

} // namespace

TEST_F(MarkupsLogicTest, CreateAddsNodeWithDisplayAndIsUndoable) {
  MarkupsNode* m = logic.createMarkups(MarkupsNode::Type::OpenCurve);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->type(), MarkupsNode::Type::OpenCurve);
  EXPECT_EQ(m->name(), "Curve");
  ASSERT_NE(m->displayNode(), nullptr);
  EXPECT_TRUE(MarkupsDisplayNode::SafeDownCast(m->displayNode()));
  EXPECT_EQ(logic.activeMarkups(), m);
  std::string id = m->id(), displayID = m->displayNode()->id();
  EXPECT_EQ(undo().size(), 1u);
  ASSERT_TRUE(undo().undo());
  EXPECT_EQ(scene->nodeByID(id), nullptr);
  EXPECT_EQ(scene->nodeByID(displayID), nullptr);
  EXPECT_EQ(logic.activeMarkups(), nullptr);
  ASSERT_TRUE(undo().redo());
  auto* back = MarkupsNode::SafeDownCast(scene->nodeByID(id));
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->referenceID(role::Display), displayID);
  EXPECT_NE(scene->nodeByID(displayID), nullptr);
  EXPECT_EQ(logic.createMarkups(MarkupsNode::Type::OpenCurve)->name(), "Curve_1");
}

TEST_F(MarkupsLogicTest, AddMoveRemoveRenameUndoRedoRestoreExactly) {
  MarkupsNode* m = logic.createMarkups(MarkupsNode::Type::PointList, "Seeds");
  EXPECT_EQ(logic.addPoint(m, {1, 2, 3}), 0);
  EXPECT_EQ(logic.addPoint(m, {4, 5, 6}, "tip"), 1);
  EXPECT_EQ(logic.addPoint(m, {7, 8, 9}), 2);
  EXPECT_EQ(m->point(0).label, "Seeds-1");
  EXPECT_EQ(m->point(1).label, "tip");
  const std::vector<ControlPoint> afterAdd = m->points();
  size_t steps = undo().size();

  EXPECT_TRUE(logic.movePoint(m, 1, {40, 50, 60}));
  EXPECT_TRUE(logic.renamePoint(m, 2, "apex"));
  EXPECT_EQ(logic.removePoints(m, {0, 2}), 2);
  ASSERT_EQ(m->pointCount(), 1);
  EXPECT_EQ(m->point(0).position, (Vec3{40, 50, 60}));
  const std::vector<ControlPoint> afterEdits = m->points();
  EXPECT_EQ(undo().size(), steps + 3);

  for (int i = 0; i < 3; ++i) ASSERT_TRUE(undo().undo());
  EXPECT_EQ(m->points(), afterAdd); // ids, labels, positions, flags
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(undo().redo());
  EXPECT_EQ(m->points(), afterEdits);
  EXPECT_EQ(undo().undoLabel(), "Delete points");
}

TEST_F(MarkupsLogicTest, UndoOfAddRemovesOnlyThatPoint) {
  MarkupsNode* m = logic.createMarkups(MarkupsNode::Type::PointList);
  logic.addPoint(m, {1, 1, 1});
  logic.addPoint(m, {2, 2, 2});
  ASSERT_TRUE(undo().undo());
  ASSERT_EQ(m->pointCount(), 1);
  EXPECT_EQ(m->point(0).position, (Vec3{1, 1, 1}));
  // The label counter was restored too: the next point reuses the label.
  logic.addPoint(m, {3, 3, 3});
  EXPECT_EQ(m->point(1).label, "Points-2");
}

TEST_F(MarkupsLogicTest, LockedNodeRefusesEditsWithoutUndoSteps) {
  MarkupsNode* m = logic.createMarkups(MarkupsNode::Type::PointList);
  logic.addPoint(m, {1, 2, 3});
  EXPECT_TRUE(logic.setLocked(m, true));
  EXPECT_FALSE(logic.setLocked(m, true));
  size_t steps = undo().size();
  EXPECT_EQ(logic.addPoint(m, {0, 0, 0}), -1);
  EXPECT_FALSE(logic.movePoint(m, 0, {9, 9, 9}));
  EXPECT_EQ(logic.removePoints(m, {0}), 0);
  EXPECT_EQ(undo().size(), steps);
  EXPECT_EQ(m->pointCount(), 1);
  ASSERT_TRUE(undo().undo()); // unlock
  EXPECT_FALSE(m->locked());
  EXPECT_TRUE(logic.movePoint(m, 0, {9, 9, 9}));
}

TEST_F(MarkupsLogicTest, LockedPointIsKeptAndNotMoved) {
  MarkupsNode* m = logic.createMarkups(MarkupsNode::Type::PointList);
  logic.addPoint(m, {1, 0, 0});
  logic.addPoint(m, {2, 0, 0});
  EXPECT_TRUE(logic.setPointLocked(m, 0, true));
  EXPECT_FALSE(logic.movePoint(m, 0, {5, 5, 5}));
  EXPECT_EQ(logic.removePoints(m, {0, 1}), 1);
  ASSERT_EQ(m->pointCount(), 1);
  EXPECT_TRUE(m->point(0).locked);
  ASSERT_TRUE(undo().undo()); // removal
  ASSERT_TRUE(undo().undo()); // lock
  EXPECT_FALSE(m->point(0).locked);
  EXPECT_EQ(m->pointCount(), 2);
}

TEST_F(MarkupsLogicTest, PlaneTakesThreePointsAndNoOpsLeaveNoStep) {
  MarkupsNode* p = logic.createMarkups(MarkupsNode::Type::Plane);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(logic.addPoint(p, {double(i), 0, 0}), i);
  size_t steps = undo().size();
  EXPECT_EQ(logic.addPoint(p, {9, 9, 9}), -1);
  EXPECT_FALSE(logic.movePoint(p, 1, {1, 0, 0}));   // same position
  EXPECT_FALSE(logic.movePoint(p, 7, {1, 0, 0}));   // no such point
  EXPECT_FALSE(logic.renamePoint(p, 0, p->point(0).label));
  EXPECT_FALSE(logic.renameMarkups(p, ""));
  EXPECT_EQ(undo().size(), steps);
}

TEST_F(MarkupsLogicTest, RenameNodeUndoes) {
  MarkupsNode* m = logic.createMarkups(MarkupsNode::Type::ClosedCurve);
  EXPECT_TRUE(logic.renameMarkups(m, "Resection line"));
  EXPECT_EQ(m->name(), "Resection line");
  ASSERT_TRUE(undo().undo());
  EXPECT_EQ(m->name(), "ClosedCurve");
}

TEST(MarkupsLogicStatic, RasLpsRoundTrip) {
  Vec3 lps{1.5, -2.0, 3.0};
  EXPECT_EQ(MarkupsLogic::lpsToRas(lps), (Vec3{-1.5, 2.0, 3.0}));
  EXPECT_EQ(MarkupsLogic::rasToLps(MarkupsLogic::lpsToRas(lps)), lps);
}

