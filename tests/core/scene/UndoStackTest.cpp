#include <gtest/gtest.h>

#include <vtkNew.h>

#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"

using namespace hepatica;

TEST(UndoStack, UndoRedoRestoresAModifiedNode) {
  vtkNew<Scene> scene;
  auto* m = scene->addNew<MarkupsNode>("Seeds");
  m->addPoint({1, 2, 3});
  {
    UndoStep step(scene, "Move point");
    step.save(m);
    m->setPointPosition(0, {10, 20, 30});
  }
  EXPECT_TRUE(scene->undoStack().canUndo());
  EXPECT_EQ(scene->undoStack().undoLabel(), "Move point");
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(m->point(0).position, (Vec3{1, 2, 3}));
  EXPECT_EQ(scene->nodeByID(m->id()), m); // restored in place, same object
  ASSERT_TRUE(scene->undoStack().redo());
  EXPECT_EQ(m->point(0).position, (Vec3{10, 20, 30}));
}

TEST(UndoStack, FirstSnapshotInAStepWins) {
  vtkNew<Scene> scene;
  auto* m = scene->addNew<MarkupsNode>();
  m->addPoint({0, 0, 0});
  {
    UndoStep step(scene, "Drag");
    step.save(m);
    m->setPointPosition(0, {1, 0, 0});
    step.save(m); // a drag saves repeatedly; only the state before the drag counts
    m->setPointPosition(0, {2, 0, 0});
  }
  EXPECT_EQ(scene->undoStack().size(), 1u);
  scene->undoStack().undo();
  EXPECT_EQ(m->point(0).position, (Vec3{0, 0, 0}));
}

TEST(UndoStack, UndoesAddingAndRemovingNodes) {
  vtkNew<Scene> scene;
  std::string id;
  {
    UndoStep step(scene, "Add model");
    id = scene->addNew<ModelNode>("Liver")->id();
  }
  EXPECT_EQ(scene->nodeCount(), 1u);
  scene->undoStack().undo();
  EXPECT_EQ(scene->nodeCount(), 0u);
  scene->undoStack().redo();
  ASSERT_NE(scene->nodeByID(id), nullptr);
  EXPECT_EQ(scene->nodeByID(id)->name(), "Liver");

  {
    UndoStep step(scene, "Delete");
    scene->removeNode(scene->nodeByID(id));
  }
  EXPECT_EQ(scene->nodeCount(), 0u);
  scene->undoStack().undo();
  ASSERT_NE(scene->nodeByID(id), nullptr); // same ID after re-adding
  EXPECT_EQ(scene->nodeByID(id)->name(), "Liver");
}

TEST(UndoStack, NewEditClearsRedoAndEmptyStepsAreDropped) {
  vtkNew<Scene> scene;
  auto* m = scene->addNew<MarkupsNode>();
  scene->undoStack().saveState(m, "Rename");
  m->setName("a");
  scene->undoStack().undo();
  EXPECT_TRUE(scene->undoStack().canRedo());
  scene->undoStack().saveState(m, "Rename");
  m->setName("b");
  EXPECT_FALSE(scene->undoStack().canRedo());
  size_t before = scene->undoStack().size();
  { UndoStep nothing(scene, "Nothing"); }
  EXPECT_EQ(scene->undoStack().size(), before);
}

TEST(UndoStack, KeepsAtMostTheMaximumNumberOfSteps) {
  vtkNew<Scene> scene;
  scene->undoStack().setMaximumSteps(3);
  auto* m = scene->addNew<MarkupsNode>();
  for (int i = 0; i < 5; ++i) {
    scene->undoStack().saveState(m);
    m->setName("n" + std::to_string(i));
  }
  EXPECT_EQ(scene->undoStack().size(), 3u);
  while (scene->undoStack().undo()) {}
  EXPECT_EQ(m->name(), "n1"); // the state before the third-last edit
}

namespace {
// Moves point 0 of a markups node along x by `dx` (already moved when recorded).
struct ShiftX : UndoChange {
  double dx;
  explicit ShiftX(double d) : dx(d) {}
  bool shift(Node& node, double by) const {
    auto* m = MarkupsNode::SafeDownCast(&node);
    if (!m || m->pointCount() == 0) return false;
    Vec3 p = m->point(0).position;
    p[0] += by;
    m->setPointPosition(0, p);
    return true;
  }
  bool revert(Node& node) const override { return shift(node, -dx); }
  bool reapply(Node& node) const override { return shift(node, dx); }
  size_t byteSize() const override { return sizeof(*this); }
};
double x0(Scene* scene, const std::string& id) {
  return MarkupsNode::SafeDownCast(scene->nodeByID(id))->point(0).position[0];
}
} // namespace

TEST(UndoStack, ChangesAndSnapshotsOfOneNodeInOneStepUndoAndRedoInOrder) {
  vtkNew<Scene> scene;
  auto* m = scene->addNew<MarkupsNode>();
  m->addPoint({0, 0, 0});
  {
    UndoStep step(scene, "Mixed");
    m->setPointPosition(0, {1, 0, 0});
    scene->undoStack().saveChange(m, std::make_shared<ShiftX>(1.0)); // 0 -> 1
    step.save(m);                                                    // snapshot at 1
    m->setPointPosition(0, {5, 0, 0});
    m->setPointPosition(0, {15, 0, 0});
    scene->undoStack().saveChange(m, std::make_shared<ShiftX>(10.0)); // 5 -> 15
  }
  EXPECT_EQ(scene->undoStack().size(), 1u);
  EXPECT_EQ(scene->undoStack().undoStepChangeBytes(), 2 * sizeof(ShiftX));
  ASSERT_TRUE(scene->undoStack().undo()); // backwards: 15 -> 5, snapshot 1, 1 -> 0
  EXPECT_EQ(x0(scene, m->id()), 0.0);
  ASSERT_TRUE(scene->undoStack().redo()); // forwards: 0 -> 1, snapshot 5, 5 -> 15
  EXPECT_EQ(x0(scene, m->id()), 15.0);
  EXPECT_EQ(scene->undoStack().changeBytes(), 2 * sizeof(ShiftX));
}

TEST(UndoStack, AChangeOutsideAStepIsAStepOfItsOwn) {
  vtkNew<Scene> scene;
  auto* m = scene->addNew<MarkupsNode>();
  m->addPoint({2, 0, 0});
  scene->undoStack().saveChange(m, nullptr, "Nothing");
  EXPECT_FALSE(scene->undoStack().canUndo());
  scene->undoStack().saveChange(m, std::make_shared<ShiftX>(2.0), "Shift");
  EXPECT_EQ(scene->undoStack().undoLabel(), "Shift");
  scene->undoStack().undo();
  EXPECT_EQ(m->point(0).position[0], 0.0);
}
