// Region undo entries of segmentation edits: the recorded change restores
// exactly the voxels before and after an edit, on every layer, holds memory
// in proportion to the edit, and interleaves with node snapshots on the
// scene's undo stack.
#include <cstring>

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include "editing/SegmentEditing.h"
#include "editing/VoxelChange.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"

using namespace hepatica;

namespace {

// Every voxel of every layer, and the segment list: the node's exact state.
struct State {
  std::vector<std::vector<unsigned char>> layers;
  std::vector<std::string> names;
  bool operator==(const State& o) const { return layers == o.layers && names == o.names; }
};

State stateOf(const SegmentationNode& seg) {
  State s;
  for (int l = 0; l < seg.layerCount(); ++l) {
    auto* p = static_cast<const unsigned char*>(seg.layer(l)->GetScalarPointer());
    s.layers.emplace_back(p, p + seg.layer(l)->GetNumberOfPoints());
  }
  for (const Segment& g : seg.segments()) s.names.push_back(g.name);
  return s;
}

struct Changes : ::testing::Test {
  vtkNew<Scene> scene;
  SegmentationNode* seg = nullptr;
  std::string liver, other;
  void make(int nx = 48, int ny = 40, int nz = 30) {
    const int dims[3] = {nx, ny, nz};
    ImageGeometry g;
    g.spacing = {0.8, 0.8, 1.5};
    seg = scene->addNew<SegmentationNode>("Seg");
    seg->setGrid(dims, g);
    liver = seg->addSegment("Liver", {1, 0, 0});
    other = seg->addSegment("Other", {0, 1, 0});
  }
  Vec3 at(int i, int j, int k) const { return seg->geometry().indexToPhysical({double(i), double(j), double(k)}); }
  std::shared_ptr<VoxelChange> stroke(const std::string& id, EditAction action, int k, double radius = 3) {
    VoxelChangeRecorder rec(*seg);
    for (int s = 0; s < 6; ++s)
      paintBrush(*seg, id, at(10 + 3 * s, 12, k), at(13 + 3 * s, 14, k), radius, BrushShape::Disc, {0, 0, 1}, action,
                 &rec);
    return rec.finish();
  }
};

} // namespace

TEST_F(Changes, RevertAndReapplyRestoreExactlyTheVoxelsBeforeAndAfter) {
  make();
  paintBrush(*seg, other, at(20, 14, 10), 4, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  const State before = stateOf(*seg);
  // Painting the liver over part of the other segment (same layer): the
  // old values differ along the runs.
  auto change = stroke(liver, EditAction::Paint, 10);
  ASSERT_TRUE(change);
  const State after = stateOf(*seg);
  ASSERT_FALSE(before == after);
  size_t differing = 0;
  for (size_t i = 0; i < before.layers[0].size(); ++i) differing += before.layers[0][i] != after.layers[0][i];
  EXPECT_EQ(change->voxels(), differing); // the runs hold the changed voxels and nothing else
  bool sawOther = false;
  for (const auto& r : change->runs()) sawOther |= r.before == seg->segment(other)->labelValue;
  EXPECT_TRUE(sawOther);

  ASSERT_TRUE(change->revert(*seg));
  EXPECT_TRUE(stateOf(*seg) == before);
  ASSERT_TRUE(change->reapply(*seg));
  EXPECT_TRUE(stateOf(*seg) == after);
}

TEST_F(Changes, AnEditThatChangesNothingRecordsNothing) {
  make();
  VoxelChangeRecorder rec(*seg);
  // Erasing an empty segment, and painting the same dab twice.
  paintBrush(*seg, liver, at(20, 20, 5), 3, BrushShape::Sphere, {0, 0, 1}, EditAction::Erase, &rec);
  EXPECT_EQ(rec.finish(), nullptr);
  paintBrush(*seg, liver, at(20, 20, 5), 3, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  paintBrush(*seg, liver, at(20, 20, 5), 3, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint, &rec);
  EXPECT_EQ(rec.finish(), nullptr);
  // Painting then erasing the same voxels within one recording nets to nothing.
  paintBrush(*seg, liver, at(30, 20, 5), 2, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint, &rec);
  paintBrush(*seg, liver, at(30, 20, 5), 2, BrushShape::Sphere, {0, 0, 1}, EditAction::Erase, &rec);
  EXPECT_EQ(rec.finish(), nullptr);
}

TEST_F(Changes, EditsOnTwoLayersAreRecordedPerLayer) {
  make();
  // Overlapping masks put "Other" on a layer of its own.
  paintBrush(*seg, liver, at(20, 20, 10), 5, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  vtkNew<vtkImageData> mask;
  mask->DeepCopy(seg->segmentMask(liver));
  seg->setSegmentMask(other, mask);
  ASSERT_EQ(seg->layerCount(), 2);
  ASSERT_NE(seg->segment(liver)->layer, seg->segment(other)->layer);
  const State before = stateOf(*seg);
  VoxelChangeRecorder rec(*seg);
  paintBrush(*seg, liver, at(26, 20, 10), 4, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint, &rec);
  paintBrush(*seg, other, at(16, 20, 10), 4, BrushShape::Sphere, {0, 0, 1}, EditAction::Erase, &rec);
  auto change = rec.finish();
  ASSERT_TRUE(change);
  bool layers[2] = {false, false};
  for (const auto& r : change->runs()) layers[r.layer] = true;
  EXPECT_TRUE(layers[0] && layers[1]);
  const State after = stateOf(*seg);
  change->revert(*seg);
  EXPECT_TRUE(stateOf(*seg) == before);
  change->reapply(*seg);
  EXPECT_TRUE(stateOf(*seg) == after);
}

TEST_F(Changes, AChangeRefusesANodeItDoesNotFit) {
  make();
  auto change = stroke(liver, EditAction::Paint, 5);
  ASSERT_TRUE(change);
  auto smaller = vtkSmartPointer<SegmentationNode>::New();
  const int dims[3] = {10, 10, 10};
  smaller->setGrid(dims, seg->geometry());
  smaller->addSegment("Liver", {1, 0, 0});
  const State untouched = stateOf(*smaller);
  EXPECT_FALSE(change->revert(*smaller));
  EXPECT_FALSE(change->reapply(*smaller));
  EXPECT_TRUE(stateOf(*smaller) == untouched);
}

TEST_F(Changes, AReplacedLayerInvalidatesTheRecording) {
  make();
  VoxelChangeRecorder rec(*seg);
  paintBrush(*seg, liver, at(20, 20, 5), 3, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint, &rec);
  // The whole node replaced meanwhile (a copy with new layer images).
  auto copy = seg->clone();
  seg->copyFrom(*copy);
  EXPECT_EQ(rec.finish(), nullptr);
  auto* elsewhere = scene->addNew<SegmentationNode>("Other");
  const int dims[3] = {8, 8, 8};
  elsewhere->setGrid(dims, seg->geometry());
  const std::string id = elsewhere->addSegment("x", {1, 1, 1});
  EXPECT_THROW(paintBrush(*elsewhere, id, {0, 0, 0}, 2, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint, &rec),
               std::invalid_argument);
}

TEST_F(Changes, FiveMillimetreDabOnA512x512x300GridCostsUnderOneMegabyte) {
  make(512, 512, 300);
  seg->setGeometry([] {
    ImageGeometry g;
    g.spacing = {0.7, 0.7, 1.5};
    return g;
  }());
  const Vec3 c{0.7 * 256, 0.7 * 256, 1.5 * 150};
  VoxelChangeRecorder rec(*seg);
  const EditResult dab = paintBrush(*seg, liver, c, 2.5, BrushShape::Disc, {0, 0, 1}, EditAction::Paint, &rec);
  ASSERT_GT(dab.changed, 30u);
  auto change = rec.finish();
  ASSERT_TRUE(change);
  EXPECT_EQ(change->voxels(), dab.changed);
  EXPECT_LT(change->byteSize(), size_t(1) << 20);
  // In fact about one run per image row of the disc.
  EXPECT_LE(change->runs().size(), size_t(dab.box.size(1)));
  scene->undoStack().saveChange(seg, change, "Paint");
  EXPECT_EQ(scene->undoStack().undoStepChangeBytes(), change->byteSize());
  // A 3D brush of 10 mm diameter through the slices costs little more.
  VoxelChangeRecorder rec3(*seg);
  paintBrush(*seg, liver, c, 5, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint, &rec3);
  EXPECT_LT(rec3.finish()->byteSize(), size_t(1) << 20);
}

TEST_F(Changes, MixedStepsOnTheUndoStackRestoreTheExactStates) {
  make();
  // stroke, segment rename (snapshot), stroke, node delete: exact states
  // after each, then all the way back and forth again.
  std::vector<State> states{stateOf(*seg)};
  const std::string nodeId = seg->id();
  scene->undoStack().saveChange(seg, stroke(liver, EditAction::Paint, 8), "Paint");
  states.push_back(stateOf(*seg));
  {
    UndoStep step(scene, "Rename");
    step.save(seg);
    seg->setSegmentName(liver, "Left lobe");
  }
  states.push_back(stateOf(*seg));
  scene->undoStack().saveChange(seg, stroke(liver, EditAction::Erase, 8, 2), "Erase");
  states.push_back(stateOf(*seg));
  {
    UndoStep step(scene, "Delete");
    scene->removeNode(seg);
  }
  ASSERT_EQ(scene->undoStack().size(), 4u);
  ASSERT_EQ(scene->nodeByID(nodeId), nullptr);

  for (int round = 0; round < 2; ++round) {
    for (int s = 3; s >= 0; --s) {
      ASSERT_TRUE(scene->undoStack().undo());
      auto* node = SegmentationNode::SafeDownCast(scene->nodeByID(nodeId));
      ASSERT_NE(node, nullptr);
      EXPECT_TRUE(stateOf(*node) == states[s]) << "undo to state " << s << ", round " << round;
    }
    for (int s = 1; s <= 3; ++s) {
      ASSERT_TRUE(scene->undoStack().redo());
      auto* node = SegmentationNode::SafeDownCast(scene->nodeByID(nodeId));
      ASSERT_NE(node, nullptr);
      EXPECT_TRUE(stateOf(*node) == states[s]) << "redo to state " << s << ", round " << round;
    }
    ASSERT_TRUE(scene->undoStack().redo());
    EXPECT_EQ(scene->nodeByID(nodeId), nullptr);
  }
}
