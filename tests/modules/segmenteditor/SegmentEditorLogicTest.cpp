// The Segment Editor's logic on a scene: strokes as undo steps, scissors,
// islands and the paper's IVC workflow (erase, re-apply the constraints).
#include <cmath>

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include "SegmentEditorLogic.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

using namespace hepatica;

namespace {

struct EditorLogic : ::testing::Test {
  vtkNew<Scene> scene;
  SegmentEditorLogic logic{scene};
  VolumeNode* ct = nullptr;
  SegmentationNode* seg = nullptr;

  void SetUp() override {
    vtkNew<vtkImageData> img;
    img->SetDimensions(80, 80, 40);
    img->AllocateScalars(VTK_SHORT, 1);
    ImageGeometry g;
    g.spacing = {1, 1, 2};
    ct = scene->addNew<VolumeNode>("CT");
    ct->setImageData(img, g);
    seg = logic.createSegmentation(ct, "Liver");
  }
  unsigned char& voxel(int i, int j, int k) {
    return *static_cast<unsigned char*>(seg->layer(0)->GetScalarPointer(i, j, k));
  }
  size_t count() const { return seg->voxelCount(logic.segmentId()); }
};

// Every layer byte and segment name of a segmentation, to compare states.
std::vector<unsigned char> nodeState(const SegmentationNode& node) {
  std::vector<unsigned char> s;
  for (int l = 0; l < node.layerCount(); ++l) {
    auto* p = static_cast<const unsigned char*>(node.layer(l)->GetScalarPointer());
    s.insert(s.end(), p, p + node.layer(l)->GetNumberOfPoints());
  }
  for (const Segment& g : node.segments()) s.insert(s.end(), g.name.begin(), g.name.end());
  return s;
}

} // namespace

TEST_F(EditorLogic, CreatesASegmentationOnTheVolumeGridAsOneUndoStep) {
  ASSERT_NE(seg, nullptr);
  EXPECT_TRUE(logic.hasTarget());
  EXPECT_EQ(logic.segmentation(), seg);
  EXPECT_EQ(seg->referenceID(role::SegmentationOf), ct->id());
  int d[3];
  seg->dimensions(d);
  EXPECT_EQ(d[0] * d[1] * d[2], 80 * 80 * 40);
  EXPECT_EQ(scene->undoStack().size(), 1u);
  scene->undoStack().undo();
  EXPECT_TRUE(scene->nodesOfType<SegmentationNode>().empty());
  EXPECT_FALSE(logic.hasTarget());
}

TEST_F(EditorLogic, AStrokeIsOneUndoStepAndEmptyClicksLeaveNone) {
  const size_t steps = scene->undoStack().size();
  logic.setBrushDiameterMM(6);
  // Erasing an empty segment changes nothing: no step.
  logic.beginStroke(EditAction::Erase, {20, 20, 20}, {0, 0, 1});
  EXPECT_EQ(logic.endStroke(), 0u);
  EXPECT_EQ(scene->undoStack().size(), steps);
  // A drag of several dabs: one step.
  logic.beginStroke(EditAction::Paint, {20, 20, 20}, {0, 0, 1});
  for (int x = 21; x <= 40; ++x) logic.continueStroke({double(x), 20, 20});
  const size_t changed = logic.endStroke();
  EXPECT_GT(changed, 100u);
  EXPECT_EQ(count(), changed);
  EXPECT_EQ(scene->undoStack().size(), steps + 1);
  EXPECT_EQ(scene->undoStack().undoLabel(), "Paint");
  // The 2D brush stays on its slice (z = 20 mm is slice 10).
  EXPECT_EQ(voxel(30, 20, 10), seg->segment(logic.segmentId())->labelValue);
  EXPECT_EQ(voxel(30, 20, 11), 0);
  scene->undoStack().undo();
  EXPECT_EQ(count(), 0u);
  scene->undoStack().redo();
  EXPECT_EQ(count(), changed);
  // The sphere brush reaches neighbouring slices.
  logic.setBrushShape(BrushShape::Sphere);
  logic.beginStroke(EditAction::Paint, {60, 60, 40}, {0, 0, 1});
  logic.endStroke();
  EXPECT_NE(voxel(60, 60, 21), 0);
  EXPECT_NE(voxel(60, 60, 19), 0);
}

TEST_F(EditorLogic, ScissorsAndIslandsAreUndoable) {
  logic.setBrushShape(BrushShape::Sphere);
  logic.setBrushDiameterMM(16);
  logic.beginStroke(EditAction::Paint, {20, 40, 40}, {0, 0, 1});
  logic.endStroke();
  logic.setBrushDiameterMM(8);
  logic.beginStroke(EditAction::Paint, {60, 40, 40}, {0, 0, 1});
  logic.endStroke();
  const size_t both = count();
  const size_t steps = scene->undoStack().size();
  // Cut the left ball through all slices with a rectangle around it.
  const std::vector<Vec3> rect{{5, 25, 40}, {35, 25, 40}, {35, 55, 40}, {5, 55, 40}};
  const size_t cut = logic.cut(rect, {0, 0, 1}, PolygonRegion::Inside, PolygonExtent::AllSlices, EditAction::Erase);
  EXPECT_GT(cut, 1000u);
  EXPECT_EQ(count(), both - cut);
  EXPECT_EQ(scene->undoStack().size(), steps + 1);
  // Cutting again where nothing is left: no step.
  EXPECT_EQ(logic.cut(rect, {0, 0, 1}, PolygonRegion::Inside, PolygonExtent::AllSlices, EditAction::Erase), 0u);
  EXPECT_EQ(scene->undoStack().size(), steps + 1);
  scene->undoStack().undo();
  EXPECT_EQ(count(), both);
  // Click the small ball away; then keep the largest of what is left.
  EXPECT_EQ(logic.removeIslandAt({0, 0, 0}), 0u); // nothing there
  const size_t small = logic.removeIslandAt({60, 40, 40});
  EXPECT_GT(small, 50u);
  EXPECT_EQ(count(), both - small);
  EXPECT_EQ(logic.keepLargestIsland(), 0u); // one island
  scene->undoStack().undo();
  EXPECT_EQ(logic.keepLargestIsland(), small);
}

TEST_F(EditorLogic, ErasedIvcOnAFewSlicesIsRemovedByTheConstraints) {
  // Liver: discs of radius 22 on slices 5-29; a vessel hole of radius 3 in
  // it on slices 10-20. "IVC": a disc of radius 5 touching the liver's edge
  // and running through all 40 slices (also above and below the liver).
  const int label = seg->segment(logic.segmentId())->labelValue;
  auto inDisc = [](int i, int j, double ci, double cj, double r) {
    return (i - ci) * (i - ci) + (j - cj) * (j - cj) <= r * r;
  };
  size_t liver = 0;
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 80; ++j)
      for (int i = 0; i < 80; ++i) {
        const bool isLiver = k >= 5 && k < 30 && inDisc(i, j, 35, 40, 22) && !(k >= 10 && k <= 20 && inDisc(i, j, 35, 40, 3));
        const bool isIvc = inDisc(i, j, 61, 40, 5);
        if (isLiver || isIvc) voxel(i, j, k) = label;
        liver += k >= 5 && k < 30 && inDisc(i, j, 35, 40, 22) && !isIvc;
      }
  seg->layer(0)->Modified();
  seg->Modified();
  // The user erases the IVC on the top slices of the liver (27-29 and the one above).
  logic.setBrushShape(BrushShape::Disc);
  logic.setBrushDiameterMM(14);
  for (int k = 27; k <= 30; ++k) {
    logic.beginStroke(EditAction::Erase, {61, 40, 2.0 * k}, {0, 0, 1});
    logic.endStroke();
  }
  const size_t steps = scene->undoStack().size();
  const size_t changed = logic.reapplyAnatomicalConstraints(ct);
  EXPECT_GT(changed, 0u);
  EXPECT_EQ(scene->undoStack().size(), steps + 1);
  EXPECT_EQ(scene->undoStack().undoLabel(), "Re-apply anatomical constraints");
  // The IVC above the cut (slices 31-39) is gone: it no longer overlaps kept slices.
  for (int k = 31; k < 40; ++k) EXPECT_EQ(voxel(61, 40, k), 0) << "slice " << k;
  // The vessel hole is filled; the liver is kept.
  EXPECT_EQ(voxel(35, 40, 15), label);
  size_t kept = 0;
  for (int k = 5; k < 30; ++k)
    for (int j = 0; j < 80; ++j)
      for (int i = 0; i < 80; ++i) kept += inDisc(i, j, 35, 40, 22) && !inDisc(i, j, 61, 40, 5) && voxel(i, j, k) == label;
  EXPECT_GE(double(kept), 0.99 * double(liver));
  // One undo brings the state after the erasing back.
  scene->undoStack().undo();
  EXPECT_EQ(voxel(61, 40, 35), label);
}

TEST_F(EditorLogic, ConstraintResultIsRefusedAfterConcurrentEdits) {
  logic.beginStroke(EditAction::Paint, {40, 40, 40}, {0, 0, 1});
  logic.endStroke();
  const auto job = logic.prepareConstraints(ct, SegmentEditorLogic::defaultConstraints());
  EXPECT_EQ(job.ct.size(), size_t(80 * 80 * 40)); // same grid: the CT is used
  const Mask result = SegmentEditorLogic::computeConstraints(job);
  logic.beginStroke(EditAction::Paint, {10, 10, 40}, {0, 0, 1});
  logic.endStroke();
  EXPECT_THROW(logic.applyConstraints(job, result), std::invalid_argument);
  logic.setTarget(nullptr, {});
  EXPECT_THROW(logic.prepareConstraints(ct, SegmentEditorLogic::defaultConstraints()), std::invalid_argument);
}

TEST_F(EditorLogic, MixedUndoRedoRestoresTheExactVoxels) {
  // stroke, segment rename, scissors, stroke, island, node delete; every
  // layer byte compared after each undo and redo.
  const auto state = nodeState;
  const std::string id = seg->id();
  const size_t base = scene->undoStack().size();
  std::vector<std::vector<unsigned char>> states{state(*seg)};
  logic.setBrushDiameterMM(8);
  logic.beginStroke(EditAction::Paint, {20, 20, 20}, {0, 0, 1});
  for (int x = 21; x <= 50; ++x) logic.continueStroke({double(x), 20 + 0.3 * (x - 20), 20});
  logic.endStroke();
  states.push_back(state(*seg));
  {
    UndoStep step(scene, "Rename segment");
    step.save(seg);
    seg->setSegmentName(logic.segmentId(), "Right lobe");
  }
  states.push_back(state(*seg));
  logic.cut({{30, 10, 20}, {40, 10, 20}, {40, 40, 20}, {30, 40, 20}}, {0, 0, 1}, PolygonRegion::Inside,
            PolygonExtent::AllSlices, EditAction::Erase);
  states.push_back(state(*seg));
  logic.setBrushShape(BrushShape::Sphere);
  logic.beginStroke(EditAction::Paint, {60, 60, 40}, {0, 0, 1});
  logic.continueStroke({62, 58, 42});
  logic.endStroke();
  states.push_back(state(*seg));
  ASSERT_GT(logic.removeIslandAt({60, 60, 40}), 0u);
  states.push_back(state(*seg));
  {
    UndoStep step(scene, "Delete");
    scene->removeNode(seg);
  }
  ASSERT_EQ(scene->undoStack().size(), base + 6);
  for (size_t s = states.size(); s-- > 0;) {
    ASSERT_TRUE(scene->undoStack().undo());
    auto* node = SegmentationNode::SafeDownCast(scene->nodeByID(id));
    ASSERT_NE(node, nullptr);
    EXPECT_TRUE(state(*node) == states[s]) << "after undo to state " << s;
  }
  for (size_t s = 1; s < states.size(); ++s) {
    ASSERT_TRUE(scene->undoStack().redo());
    EXPECT_TRUE(state(*SegmentationNode::SafeDownCast(scene->nodeByID(id))) == states[s]) << "after redo to " << s;
  }
  ASSERT_TRUE(scene->undoStack().redo());
  EXPECT_EQ(scene->nodeByID(id), nullptr);
}

TEST_F(EditorLogic, EditUndoStepsHoldOnlyTheChangedVoxels) {
  // On a 512 x 512 x 300 grid a snapshot would hold 78.6 MB per step.
  vtkNew<Scene> big;
  auto* node = big->addNew<SegmentationNode>("Big");
  const int dims[3] = {512, 512, 300};
  ImageGeometry g;
  g.spacing = {0.7, 0.7, 1.5};
  node->setGrid(dims, g);
  SegmentEditorLogic editor(big);
  editor.setTarget(node, node->addSegment("Liver", {1, 0, 0}));
  const Vec3 c{0.7 * 256, 0.7 * 256, 1.5 * 150};
  editor.setBrushDiameterMM(5);
  editor.beginStroke(EditAction::Paint, c, {0, 0, 1});
  const size_t dab = editor.endStroke();
  ASSERT_GT(dab, 30u);
  EXPECT_EQ(big->undoStack().size(), 1u);
  EXPECT_LT(big->undoStack().undoStepChangeBytes(), size_t(1) << 20);
  // A stroke of 40 dabs: still far below a megabyte.
  editor.beginStroke(EditAction::Paint, c, {0, 0, 1});
  for (int d = 1; d <= 40; ++d) editor.continueStroke({c[0] + 0.8 * d, c[1] + 0.5 * d, c[2]});
  editor.endStroke();
  EXPECT_GT(big->undoStack().undoStepChangeBytes(), 0u);
  EXPECT_LT(big->undoStack().undoStepChangeBytes(), size_t(1) << 20);
  // Scissors through all slices hold what they cut, not the grid.
  const size_t cut = editor.cut({{c[0] - 5, c[1] - 5, c[2]}, {c[0] + 5, c[1] - 5, c[2]}, {c[0] + 5, c[1] + 5, c[2]},
                                 {c[0] - 5, c[1] + 5, c[2]}},
                                {0, 0, 1}, PolygonRegion::Outside, PolygonExtent::AllSlices, EditAction::Erase);
  EXPECT_GT(cut, 0u);
  EXPECT_LT(big->undoStack().undoStepChangeBytes(), size_t(1) << 20);
  EXPECT_EQ(big->undoStack().size(), 3u);
}

TEST_F(EditorLogic, ConstraintsUndoStepHoldsOnlyTheChangedVoxels) {
  // 512 x 512 x 60: a snapshot of the node would hold 15.7 MB.
  vtkNew<Scene> big;
  auto* node = big->addNew<SegmentationNode>("Big");
  const int dims[3] = {512, 512, 60};
  node->setGrid(dims, ImageGeometry{});
  SegmentEditorLogic editor(big);
  const std::string id = node->addSegment("Liver", {1, 0, 0});
  editor.setTarget(node, id);
  // A cylinder of radius 150 with a vessel hole of radius 6 (slices 15-44)
  // and a stray island: the constraints fill the hole and drop the island.
  auto* v = static_cast<unsigned char*>(node->layer(0)->GetScalarPointer());
  const unsigned char label = static_cast<unsigned char>(node->segment(id)->labelValue);
  auto r2 = [](int i, int j, int ci, int cj) { return (i - ci) * (i - ci) + (j - cj) * (j - cj); };
  for (int k = 5; k < 55; ++k)
    for (int j = 0; j < 512; ++j)
      for (int i = 0; i < 512; ++i) {
        const bool liver = r2(i, j, 220, 256) <= 150 * 150 && !(k >= 15 && k < 45 && r2(i, j, 220, 256) <= 36);
        const bool island = k >= 25 && k < 29 && r2(i, j, 470, 470) <= 16;
        if (liver || island) v[(size_t(k) * 512 + j) * 512 + i] = label;
      }
  node->layer(0)->Modified();
  node->Modified();
  const auto before = nodeState(*node);
  const size_t changed = editor.reapplyAnatomicalConstraints(nullptr);
  EXPECT_EQ(changed, size_t(30 * 113 + 4 * 49));  // the hole's voxels and the island's
  EXPECT_EQ(v[(size_t(30) * 512 + 256) * 512 + 220], label);  // hole filled
  EXPECT_EQ(v[(size_t(26) * 512 + 470) * 512 + 470], 0);      // island gone
  ASSERT_EQ(big->undoStack().size(), 1u);
  EXPECT_EQ(big->undoStack().undoLabel(), "Re-apply anatomical constraints");
  const size_t snapshot = size_t(512) * 512 * 60;
  EXPECT_GT(big->undoStack().undoStepChangeBytes(), 0u);
  EXPECT_LT(big->undoStack().undoStepChangeBytes(), snapshot / 100) << "the entry holds the changed runs only";
  const auto after = nodeState(*node);
  ASSERT_TRUE(big->undoStack().undo());
  EXPECT_TRUE(nodeState(*node) == before);
  ASSERT_TRUE(big->undoStack().redo());
  EXPECT_TRUE(nodeState(*node) == after);
}

TEST_F(EditorLogic, ConstraintsFillingAnotherSegmentKeepBothAndUndoExactly) {
  // The liver's vessel hole holds a "Vessel" segment of the same layer: the
  // filled liver must not take its voxels from it.
  const std::string liverId = logic.segmentId();
  const std::string vesselId = seg->addSegment("Vessel", {0, 0, 1});
  ASSERT_EQ(seg->segment(vesselId)->layer, seg->segment(liverId)->layer);
  const unsigned char liver = static_cast<unsigned char>(seg->segment(liverId)->labelValue);
  const unsigned char vessel = static_cast<unsigned char>(seg->segment(vesselId)->labelValue);
  for (int k = 5; k < 30; ++k)
    for (int j = 0; j < 80; ++j)
      for (int i = 0; i < 80; ++i) {
        const int d2 = (i - 40) * (i - 40) + (j - 40) * (j - 40);
        if (d2 <= 20 * 20) voxel(i, j, k) = d2 <= 9 && k >= 10 && k < 20 ? vessel : liver;
      }
  seg->layer(0)->Modified();
  seg->Modified();
  const size_t vesselVoxels = seg->voxelCount(vesselId);
  ASSERT_GT(vesselVoxels, 200u);
  const auto before = nodeState(*seg);
  logic.setTarget(seg, liverId);
  EXPECT_EQ(logic.reapplyAnatomicalConstraints(nullptr), vesselVoxels);
  EXPECT_EQ(seg->voxelCount(vesselId), vesselVoxels);
  EXPECT_EQ(seg->voxelCount(liverId), size_t(25) * 1257);  // the full discs, vessel included
  const auto after = nodeState(*seg);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_TRUE(nodeState(*seg) == before);
  ASSERT_TRUE(scene->undoStack().redo());
  EXPECT_TRUE(nodeState(*seg) == after);
  // Nothing left to change: no step.
  const size_t steps = scene->undoStack().size();
  EXPECT_EQ(logic.reapplyAnatomicalConstraints(nullptr), 0u);
  EXPECT_EQ(scene->undoStack().size(), steps);
}
