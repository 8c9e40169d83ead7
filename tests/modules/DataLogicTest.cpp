#include <filesystem>

#include <gtest/gtest.h>

#include <vtkNew.h>

#include "DataLogic.h"
#include "TestData.h"
#include "io/IOCommon.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

using namespace hepatica;

namespace {

struct DataLogicTest : ::testing::Test {
  vtkNew<Scene> scene;
  DataLogic logic{scene};

  ModelNode* addModel(const std::string& name) {
    auto* m = scene->addNew<ModelNode>(name);
    m->ensureDisplayNode();
    return m;
  }
};

} // namespace

TEST_F(DataLogicTest, EditableNodesSkipDisplayNodes) {
  addModel("Liver");
  scene->addNew<VolumeNode>("CT")->ensureDisplayNode();
  auto nodes = logic.editableNodes();
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_EQ(nodes[0]->name(), "Liver");
  EXPECT_EQ(DataLogic::groupOf(nodes[0]), "Models");
  EXPECT_EQ(DataLogic::groupOf(nodes[1]), "Volumes");
  EXPECT_EQ(scene->nodeCount(), 4u);
}

TEST_F(DataLogicTest, DeleteAndUndoBringBackNodeWithItsDisplayNode) {
  ModelNode* liver = addModel("Liver");
  addModel("Portal vein");
  const std::string id = liver->id(), displayID = liver->displayNode()->id();
  liver->modelDisplay()->setColor({0.1, 0.2, 0.3});

  logic.deleteNodes({liver});
  EXPECT_EQ(scene->nodeByID(id), nullptr);
  EXPECT_EQ(scene->nodeByID(displayID), nullptr);
  EXPECT_EQ(scene->nodeCount(), 2u);
  EXPECT_EQ(scene->undoStack().undoLabel(), "Delete Liver");

  ASSERT_TRUE(scene->undoStack().undo());
  auto* back = ModelNode::SafeDownCast(scene->nodeByID(id));
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->name(), "Liver");
  ASSERT_NE(back->modelDisplay(), nullptr);
  EXPECT_EQ(back->modelDisplay()->id(), displayID);
  EXPECT_EQ(back->modelDisplay()->color(), (Color{0.1, 0.2, 0.3}));

  ASSERT_TRUE(scene->undoStack().redo());
  EXPECT_EQ(scene->nodeByID(id), nullptr);
  EXPECT_EQ(scene->nodeByID(displayID), nullptr);
}

TEST_F(DataLogicTest, DeleteSeveralIsOneStep) {
  ModelNode* a = addModel("A");
  ModelNode* b = addModel("B");
  logic.deleteNodes({a, b});
  EXPECT_EQ(scene->nodeCount(), 0u);
  EXPECT_EQ(scene->undoStack().size(), 1u);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(scene->nodeCount(), 4u);
}

TEST_F(DataLogicTest, RenameAndVisibilityAreUndoable) {
  ModelNode* m = addModel("Liver");
  EXPECT_TRUE(logic.renameNode(m, "Liver (left)"));
  EXPECT_FALSE(logic.renameNode(m, "Liver (left)"));
  EXPECT_FALSE(logic.renameNode(m, ""));
  EXPECT_TRUE(DataLogic::isVisible(m));
  EXPECT_TRUE(logic.setVisible(m, false));
  EXPECT_FALSE(m->displayNode()->visible());
  EXPECT_FALSE(logic.setVisible(m, false));
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_TRUE(m->displayNode()->visible());
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(m->name(), "Liver");
}

TEST_F(DataLogicTest, HidingANodeWithoutDisplayCreatesOneAndUndoRemovesIt) {
  auto* m = scene->addNew<MarkupsNode>("Seeds");
  ASSERT_EQ(m->displayNode(), nullptr);
  EXPECT_TRUE(logic.setVisible(m, false));
  ASSERT_NE(m->displayNode(), nullptr);
  EXPECT_FALSE(m->displayNode()->visible());
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(m->displayNode(), nullptr);
  EXPECT_EQ(scene->nodeCount(), 1u);
}

TEST_F(DataLogicTest, SaveErrorsNameTheFileAndReason) {
  auto* t = scene->addNew<TransformNode>("T");
  EXPECT_TRUE(DataLogic::saveExtensions(t).empty());
  EXPECT_THROW(DataLogic::saveNode(t, "/tmp/t.h5"), io::IOError);

  auto* m = scene->addNew<MarkupsNode>("Seeds");
  m->addPoint({1, 2, 3});
  const std::string bad = "/nonexistent-dir/sub/seeds.mrk.json";
  try {
    DataLogic::saveNode(m, bad);
    FAIL() << "expected an IOError";
  } catch (const io::IOError& e) {
    EXPECT_NE(std::string(e.what()).find("seeds.mrk.json"), std::string::npos) << e.what();
    EXPECT_FALSE(e.reason.empty());
  }
}

TEST_F(DataLogicTest, SavesAMarkupsFile) {
  auto* m = scene->addNew<MarkupsNode>("Seeds");
  m->addPoint({1, 2, 3});
  auto dir = test::tempDir("data-save");
  auto path = (dir / "seeds.mrk.json").string();
  ASSERT_EQ(DataLogic::saveExtensions(m).front(), ".mrk.json");
  DataLogic::saveNode(m, path);
  EXPECT_TRUE(std::filesystem::exists(path));
  std::filesystem::remove_all(dir);
}
