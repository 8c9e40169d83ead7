#include <cmath>

#include <gtest/gtest.h>

#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkSphereSource.h>

#include "ModelsLogic.h"
#include "scene/DisplayNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"

using namespace hepatica;

namespace {

struct ModelsLogicTest : ::testing::Test {
  vtkNew<Scene> scene;
  ModelsLogic logic{scene};
  ModelNode* sphere = nullptr;

  void SetUp() override {
    vtkNew<vtkSphereSource> source;
    source->SetRadius(10);
    source->SetThetaResolution(64);
    source->SetPhiResolution(64);
    source->Update();
    vtkNew<vtkPolyData> mesh;
    mesh->DeepCopy(source->GetOutput());
    vtkNew<vtkDoubleArray> distance;
    distance->SetName("distance");
    for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) distance->InsertNextValue(mesh->GetPoint(i)[2]);
    mesh->GetPointData()->AddArray(distance);
    sphere = scene->addNew<ModelNode>("Tumour");
    sphere->setPolyData(mesh);
    sphere->ensureDisplayNode();
    scene->undoStack().clear();
  }
};

} // namespace

TEST_F(ModelsLogicTest, ColourAndOpacityEditTheDisplayNodeWithUndo) {
  ModelDisplayNode* d = sphere->modelDisplay();
  const Color before = d->color();
  EXPECT_TRUE(logic.setColor(sphere, {0.2, 0.4, 0.6}));
  EXPECT_EQ(d->color(), (Color{0.2, 0.4, 0.6}));
  EXPECT_FALSE(logic.setColor(sphere, {0.2, 0.4, 0.6})); // no-op: no step
  EXPECT_TRUE(logic.setOpacity(sphere, 0.3));
  EXPECT_DOUBLE_EQ(d->opacity(), 0.3);
  EXPECT_EQ(scene->undoStack().size(), 2u);

  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_DOUBLE_EQ(d->opacity(), 1.0);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(d->color(), before);
  ASSERT_TRUE(scene->undoStack().redo());
  EXPECT_EQ(d->color(), (Color{0.2, 0.4, 0.6}));
}

TEST_F(ModelsLogicTest, FlagsAndScalarsAreUndoable) {
  ModelDisplayNode* d = sphere->modelDisplay();
  EXPECT_TRUE(logic.setVisible(sphere, false));
  EXPECT_TRUE(logic.setEdgesVisible(sphere, true));
  EXPECT_TRUE(logic.setSliceIntersectionVisible(sphere, false));
  EXPECT_TRUE(logic.setScalarColoring(sphere, "distance", "viridis", -10, 10));
  EXPECT_EQ(d->activeScalars(), "distance");
  EXPECT_EQ(d->colorMap(), "viridis");
  EXPECT_EQ(d->scalarRange()[1], 10);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_TRUE(d->visible());
  EXPECT_FALSE(d->edgesVisible());
  EXPECT_TRUE(d->sliceIntersectionVisible());
  EXPECT_EQ(d->activeScalars(), "");
}

TEST_F(ModelsLogicTest, OpacityDragIsOneStep) {
  logic.beginInteraction(sphere, "Model opacity");
  for (int i = 10; i >= 0; --i) logic.setOpacity(sphere, i / 10.0);
  logic.endInteraction();
  EXPECT_EQ(scene->undoStack().size(), 1u);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_DOUBLE_EQ(sphere->modelDisplay()->opacity(), 1.0);
}

TEST_F(ModelsLogicTest, MissingDisplayNodeIsCreatedAndUndoneTogether) {
  auto* m = scene->addNew<ModelNode>("Bare");
  m->setPolyData(sphere->polyData());
  size_t nodes = scene->nodeCount();
  EXPECT_TRUE(logic.setColor(m, {1, 0, 0}));
  ASSERT_NE(m->modelDisplay(), nullptr);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(m->modelDisplay(), nullptr);
  EXPECT_EQ(scene->nodeCount(), nodes);
}

TEST_F(ModelsLogicTest, InfoGivesAreaAndVolumeOfClosedSurfaces) {
  ModelInfo i = ModelsLogic::info(sphere);
  ASSERT_TRUE(i.valid);
  EXPECT_GT(i.points, 1000);
  EXPECT_TRUE(i.closed);
  EXPECT_NEAR(i.volume, 4.0 / 3.0 * M_PI * 1000.0, 0.02 * 4188.8);
  EXPECT_NEAR(i.surfaceArea, 4.0 * M_PI * 100.0, 0.02 * 1256.6);
  EXPECT_NEAR(i.bounds[1], 10.0, 0.1);

  vtkNew<vtkPlaneSource> plane;
  plane->Update();
  auto* flat = scene->addNew<ModelNode>("Plane");
  flat->setPolyData(plane->GetOutput());
  ModelInfo f = ModelsLogic::info(flat);
  EXPECT_FALSE(f.closed);
  EXPECT_NEAR(f.surfaceArea, 1.0, 1e-9);
  EXPECT_EQ(f.volume, 0.0);
}

TEST_F(ModelsLogicTest, ListsNamedArrays) {
  auto arrays = ModelsLogic::scalarArrays(sphere);
  bool found = false;
  for (const auto& a : arrays)
    if (a.name == "distance") {
      found = true;
      EXPECT_TRUE(a.pointData);
      EXPECT_NEAR(a.range[0], -10, 1e-6);
      EXPECT_NEAR(a.range[1], 10, 1e-6);
    }
  EXPECT_TRUE(found);
}
