#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkNew.h>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

using namespace hepatica;

namespace {
// Counts events of one kind fired by an object.
struct EventCounter {
  EventCounter(vtkObject* obj, unsigned long event) {
    cb->SetClientData(this);
    cb->SetCallback([](vtkObject*, unsigned long, void* client, void* callData) {
      auto* self = static_cast<EventCounter*>(client);
      ++self->count;
      self->lastCallData = callData;
    });
    obj->AddObserver(event, cb);
  }
  vtkNew<vtkCallbackCommand> cb;
  int count = 0;
  void* lastCallData = nullptr;
};
} // namespace

TEST(Scene, AssignsUniqueIDsPerKind) {
  vtkNew<Scene> scene;
  auto* v1 = scene->addNew<VolumeNode>("CT");
  auto* v2 = scene->addNew<VolumeNode>("CT");
  auto* m = scene->addNew<ModelNode>();
  EXPECT_EQ(v1->id(), "Volume1");
  EXPECT_EQ(v2->id(), "Volume2");
  EXPECT_EQ(m->id(), "Model1");
  EXPECT_EQ(scene->nodeByID("Volume2"), v2);
  EXPECT_EQ(scene->nodeCount(), 3u);
  EXPECT_EQ(m->name(), "Model"); // default name from kind
}

TEST(Scene, KeepsAFreeExistingIDAndReplacesATakenOne) {
  vtkNew<Scene> scene;
  auto* a = scene->addNew<VolumeNode>();
  vtkNew<VolumeNode> b;
  b->setName("b");
  scene->addNode(b); // fresh ID
  EXPECT_NE(b->id(), a->id());
  vtkSmartPointer<Node> copy = a->clone(); // same ID as a
  scene->addNode(copy);
  EXPECT_NE(copy->id(), a->id());
}

TEST(Scene, FiresAddRemoveAndModifiedEvents) {
  vtkNew<Scene> scene;
  EventCounter added(scene, Scene::NodeAddedEvent);
  EventCounter removed(scene, Scene::NodeRemovedEvent);
  EventCounter modified(scene, Scene::NodeModifiedEvent);
  auto* v = scene->addNew<VolumeNode>();
  EXPECT_EQ(added.count, 1);
  EXPECT_EQ(added.lastCallData, v);
  v->setName("renamed");
  EXPECT_EQ(modified.count, 1);
  EXPECT_EQ(modified.lastCallData, v);
  scene->removeNode(v);
  EXPECT_EQ(removed.count, 1);
  v = nullptr;
  EXPECT_EQ(scene->nodeCount(), 0u);
}

TEST(Scene, StartEndModifyBatchesIntoOneEvent) {
  vtkNew<Scene> scene;
  auto* m = scene->addNew<MarkupsNode>("F");
  EventCounter modified(m, vtkCommand::ModifiedEvent);
  {
    ModifyScope batch(m);
    m->addPoint({1, 2, 3});
    m->addPoint({4, 5, 6});
    m->setName("Fiducials");
    EXPECT_EQ(modified.count, 0);
  }
  EXPECT_EQ(modified.count, 1);
  // Nested scopes fire once at the outermost end.
  {
    ModifyScope outer(m);
    {
      ModifyScope inner(m);
      m->setPointPosition(0, {0, 0, 0});
    }
    EXPECT_EQ(modified.count, 1);
  }
  EXPECT_EQ(modified.count, 2);
  // A scope with no change fires nothing.
  { ModifyScope idle(m); }
  EXPECT_EQ(modified.count, 2);
}

TEST(Scene, BatchProcessingEventsNest) {
  vtkNew<Scene> scene;
  EventCounter start(scene, Scene::StartBatchProcessEvent);
  EventCounter end(scene, Scene::EndBatchProcessEvent);
  scene->startBatch();
  scene->startBatch();
  EXPECT_TRUE(scene->isBatchProcessing());
  scene->endBatch();
  EXPECT_EQ(end.count, 0);
  scene->endBatch();
  EXPECT_EQ(start.count, 1);
  EXPECT_EQ(end.count, 1);
  EXPECT_FALSE(scene->isBatchProcessing());
}

TEST(Scene, ReferencesResolveThroughTheScene) {
  vtkNew<Scene> scene;
  auto* ct = scene->addNew<VolumeNode>("CT");
  auto* seg = scene->addNew<SegmentationNode>("Liver");
  auto* lm = scene->addNew<MarkupsNode>("Landmarks");
  seg->setReference(role::SegmentationOf, ct->id());
  lm->addReference(role::ReferenceVolume, ct->id());
  EXPECT_EQ(seg->referenced<VolumeNode>(role::SegmentationOf), ct);
  auto refs = scene->referencingNodes(ct);
  ASSERT_EQ(refs.size(), 2u);
  EXPECT_EQ(scene->referencingNodes(ct, role::SegmentationOf).size(), 1u);
  scene->removeNode(ct);
  EXPECT_EQ(seg->referencedNode(role::SegmentationOf), nullptr); // dangling ID resolves to nothing
}

TEST(Scene, EnsureDisplayNodeCreatesTheRightKindOnce) {
  vtkNew<Scene> scene;
  auto* v = scene->addNew<VolumeNode>("CT");
  DisplayNode* d = v->ensureDisplayNode();
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(VolumeDisplayNode::SafeDownCast(d));
  EXPECT_TRUE(d->hideFromEditors());
  EXPECT_EQ(v->ensureDisplayNode(), d);
  scene->removeNodeAndDisplays(v);
  EXPECT_EQ(scene->nodeCount(), 0u);
}

TEST(Scene, UniqueNameAndLayout) {
  vtkNew<Scene> scene;
  scene->addNew<ModelNode>("Liver");
  EXPECT_EQ(scene->uniqueName("Liver"), "Liver_1");
  EXPECT_EQ(scene->uniqueName("Spleen"), "Spleen");
  EventCounter layout(scene, Scene::LayoutChangedEvent);
  scene->setLayout("fourUp");
  scene->setLayout("fourUp");
  EXPECT_EQ(layout.count, 1);
  EXPECT_EQ(scene->layout(), "fourUp");
}

TEST(Scene, TakeContentFromMovesNodesWithTheirIDs) {
  vtkNew<Scene> loaded;
  auto* ct = loaded->addNew<VolumeNode>("CT");
  ct->ensureDisplayNode();
  loaded->setLayout("3dOnly");
  vtkNew<Scene> scene;
  scene->addNew<ModelNode>("old");
  EventCounter endBatch(scene, Scene::EndBatchProcessEvent);
  scene->takeContentFrom(*loaded);
  EXPECT_EQ(loaded->nodeCount(), 0u);
  ASSERT_EQ(scene->nodeCount(), 2u);
  EXPECT_EQ(scene->nodeByID("Volume1"), ct);
  EXPECT_EQ(ct->scene(), scene.GetPointer());
  EXPECT_NE(ct->displayNode(), nullptr);
  EXPECT_EQ(scene->layout(), "3dOnly");
  EXPECT_EQ(endBatch.count, 1);
  EXPECT_FALSE(scene->undoStack().canUndo());
}
