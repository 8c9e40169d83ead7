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
