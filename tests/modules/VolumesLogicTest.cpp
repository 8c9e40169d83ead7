#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>

#include "VolumesLogic.h"
#include "scene/DisplayNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

using namespace hepatica;

namespace {

struct VolumesLogicTest : ::testing::Test {
  vtkNew<Scene> scene;
  VolumesLogic logic{scene};
  VolumeNode* volume = nullptr;

  void SetUp() override {
    vtkNew<vtkImageData> image;
    image->SetDimensions(10, 8, 6);
    image->AllocateScalars(VTK_SHORT, 1);
    auto* p = static_cast<short*>(image->GetScalarPointer());
    for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i) p[i] = static_cast<short>(i % 200 - 100);
    ImageGeometry g;
    g.spacing = {0.8, 0.8, 2.0};
    g.origin = {-5, 3, 7};
    volume = scene->addNew<VolumeNode>("CT");
    volume->setImageData(image, g);
    volume->ensureDisplayNode();
    scene->undoStack().clear();
  }
};

} // namespace

TEST_F(VolumesLogicTest, InfoDescribesTheVolume) {
  VolumeInfo i = VolumesLogic::info(volume);
  ASSERT_TRUE(i.valid);
  EXPECT_EQ(i.dimensions[0], 10);
  EXPECT_EQ(i.dimensions[2], 6);
  EXPECT_EQ(i.spacing, (Vec3{0.8, 0.8, 2.0}));
  EXPECT_EQ(i.origin, (Vec3{-5, 3, 7}));
  EXPECT_EQ(i.scalarType, "short");
  EXPECT_DOUBLE_EQ(i.range[0], -100);
  EXPECT_DOUBLE_EQ(i.range[1], 99);
  EXPECT_GT(i.sizeMB, 0);
  EXPECT_FALSE(VolumesLogic::info(nullptr).valid);
}

TEST_F(VolumesLogicTest, PresetsAndDisplayEditsAreUndoable) {
  ASSERT_EQ(VolumesLogic::presets().size(), 4u);
  EXPECT_TRUE(logic.applyPreset(volume, "Liver"));
  EXPECT_DOUBLE_EQ(volume->volumeDisplay()->window(), 150);
  EXPECT_DOUBLE_EQ(volume->volumeDisplay()->level(), 90);
  EXPECT_TRUE(logic.applyPreset(volume, "Lung"));
  EXPECT_DOUBLE_EQ(volume->volumeDisplay()->level(), -600);
  EXPECT_FALSE(logic.applyPreset(volume, "Lung"));
  EXPECT_FALSE(logic.applyPreset(volume, "Brain"));
  EXPECT_TRUE(logic.setColorMap(volume, "viridis"));
  EXPECT_TRUE(logic.setInterpolate(volume, false));
  EXPECT_EQ(scene->undoStack().size(), 4u);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_DOUBLE_EQ(volume->volumeDisplay()->window(), 150);
  EXPECT_EQ(volume->volumeDisplay()->colorMap(), "grey");
  EXPECT_TRUE(volume->volumeDisplay()->interpolate());
}

TEST_F(VolumesLogicTest, AnInteractionIsOneUndoStep) {
  logic.beginInteraction(volume, "Window/level");
  for (int w = 100; w < 200; w += 10) logic.setWindowLevel(volume, w, 40);
  logic.endInteraction();
  EXPECT_EQ(scene->undoStack().size(), 1u);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_DOUBLE_EQ(volume->volumeDisplay()->window(), 400);
}

TEST_F(VolumesLogicTest, ResampleAddsANamedVolumeUndoably) {
  volume->volumeDisplay()->setWindowLevel(150, 90);
  size_t before = scene->nodeCount();
  VolumeNode* out = logic.resample(volume, {1.6, 1.6, 1.0}, Interpolation::Linear);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->name(), "CT_resampled");
  int dims[3];
  out->imageData()->GetDimensions(dims);
  EXPECT_EQ(dims[0], 5);
  EXPECT_EQ(dims[1], 4);
  EXPECT_EQ(dims[2], 12);
  ASSERT_NE(out->volumeDisplay(), nullptr);
  EXPECT_DOUBLE_EQ(out->volumeDisplay()->window(), 150); // display copied from the source
  EXPECT_EQ(scene->nodeCount(), before + 2);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(scene->nodeCount(), before);
}

TEST_F(VolumesLogicTest, CancelledResampleLeavesTheSceneUnchanged) {
  size_t before = scene->nodeCount();
  Progress progress;
  progress.cancel();
  EXPECT_THROW(logic.resample(volume, {0.5, 0.5, 0.5}, Interpolation::Cubic, progress), Cancelled);
  EXPECT_EQ(scene->nodeCount(), before);
  EXPECT_EQ(scene->undoStack().size(), 0u);
  EXPECT_THROW(VolumesLogic::prepareResample(volume, {1, -1, 1}, Interpolation::Linear), std::invalid_argument);
}
