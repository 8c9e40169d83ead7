// Segment editing on a 512 x 512 x 300 segmentation (0.7 x 0.7 x 1.5 mm)
// holding a liver-sized ball: brush dabs (2D disc, 3D sphere), a scissors
// cut through all slices, keep-largest-island, the signed surface
// distance map of the Review module, and the undo entry of a stroke: a
// snapshot of the node (before) or the changed voxels (VoxelChange, now),
// per stroke and for 50 strokes.
// Run: ./bin/hepatica_bench_editing --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cmath>
#include <fstream>

#include <unistd.h>

#include <benchmark/benchmark.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include "editing/SegmentEditing.h"
#include "editing/VoxelChange.h"
#include "evaluation/SurfaceDistanceMap.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"

using namespace hepatica;

namespace {

struct Case {
  vtkNew<Scene> scene;
  SegmentationNode* seg = nullptr;
  std::string id;
  Case() {
    const int dims[3] = {512, 512, 300};
    ImageGeometry g;
    g.spacing = {0.7, 0.7, 1.5};
    seg = scene->addNew<SegmentationNode>("Liver");
    seg->setGrid(dims, g);
    id = seg->addSegment("Liver", {1, 0, 0});
    // A ball of radius 80 mm in the middle (1.4 M voxels of "liver").
    paintBrush(*seg, id, centre(), 80, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  }
  Vec3 centre() const { return {0.7 * 256, 0.7 * 256, 1.5 * 150}; }
};

Case& sharedCase() {
  static Case c;
  return c;
}

// One dab of a 10 mm brush moving along the ball's edge: every dab changes voxels.
void BM_BrushDab(benchmark::State& state) {
  Case& c = sharedCase();
  const BrushShape shape = state.range(0) ? BrushShape::Sphere : BrushShape::Disc;
  int step = 0;
  for (auto _ : state) {
    const double a = 0.05 * step++;
    const Vec3 p{c.centre()[0] + 80 * std::cos(a), c.centre()[1] + 80 * std::sin(a), c.centre()[2]};
    const EditAction action = (step / 60) % 2 ? EditAction::Erase : EditAction::Paint;
    benchmark::DoNotOptimize(paintBrush(*c.seg, c.id, p, 5, shape, {0, 0, 1}, action));
  }
}
BENCHMARK(BM_BrushDab)->Arg(0)->Arg(1)->ArgName("sphere")->Unit(benchmark::kMillisecond);

// What an undo step costs at the start of a stroke: a snapshot of the node.
void BM_UndoSnapshot(benchmark::State& state) {
  Case& c = sharedCase();
  for (auto _ : state) benchmark::DoNotOptimize(c.seg->clone());
}
BENCHMARK(BM_UndoSnapshot)->Unit(benchmark::kMillisecond);

// A stroke of 40 dabs of a 10 mm disc along the ball's edge (paint, then
// erase on the next stroke) with its undo entry.
void stroke(Case& c, int n, bool snapshot) {
  const EditAction action = n % 2 ? EditAction::Erase : EditAction::Paint;
  const double a0 = 0.7 * (n / 2);
  auto dabs = [&](VoxelChangeRecorder* rec) {
    for (int d = 0; d < 40; ++d) {
      const double a = a0 + 0.012 * d;
      const Vec3 p{c.centre()[0] + 80 * std::cos(a), c.centre()[1] + 80 * std::sin(a), c.centre()[2]};
      paintBrush(*c.seg, c.id, p, p, 5, BrushShape::Disc, {0, 0, 1}, action, rec);
    }
  };
  if (snapshot) {
    UndoStep step(c.scene, "Paint");
    step.save(c.seg);
    dabs(nullptr);
  } else {
    VoxelChangeRecorder rec(*c.seg);
    dabs(&rec);
    c.scene->undoStack().saveChange(c.seg, rec.finish(), "Paint");
  }
}

double residentMB() {
  long pages = 0, resident = 0;
  std::ifstream("/proc/self/statm") >> pages >> resident;
  return resident * double(sysconf(_SC_PAGESIZE)) / (1 << 20);
}

void BM_StrokeWithUndo(benchmark::State& state) {
  Case& c = sharedCase();
  const bool snapshot = state.range(0);
  c.scene->undoStack().clear();
  c.scene->undoStack().setMaximumSteps(4); // the snapshots' memory stays bounded here
  int n = 0;
  for (auto _ : state) stroke(c, n++, snapshot);
  c.scene->undoStack().clear();
  c.scene->undoStack().setMaximumSteps(50);
}
BENCHMARK(BM_StrokeWithUndo)->Arg(0)->Arg(1)->ArgName("snapshot")->Unit(benchmark::kMillisecond);

// Memory after 50 strokes (the undo stack's default depth): resident growth
// of the process and the bytes the change entries report.
void BM_FiftyStrokesMemory(benchmark::State& state) {
  Case& c = sharedCase();
  const bool snapshot = state.range(0);
  for (auto _ : state) {
    c.scene->undoStack().clear();
    const double before = residentMB();
    for (int n = 0; n < 50; ++n) stroke(c, n, snapshot);
    state.counters["resident_growth_MB"] = residentMB() - before;
    state.counters["undo_change_bytes"] = double(c.scene->undoStack().changeBytes());
    state.counters["steps"] = double(c.scene->undoStack().size());
    while (c.scene->undoStack().undo()) {}
    c.scene->undoStack().clear();
  }
}
BENCHMARK(BM_FiftyStrokesMemory)->Arg(0)->Arg(1)->ArgName("snapshot")->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ScissorsAllSlices(benchmark::State& state) {
  Case& c = sharedCase();
  const Vec3 o = c.centre();
  const std::vector<Vec3> square{{o[0] - 20, o[1] - 20, o[2]}, {o[0] + 20, o[1] - 20, o[2]},
                                 {o[0] + 20, o[1] + 20, o[2]}, {o[0] - 20, o[1] + 20, o[2]}};
  int n = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(editPolygon(*c.seg, c.id, square, {0, 0, 1}, PolygonRegion::Inside,
                                         PolygonExtent::AllSlices, n++ % 2 ? EditAction::Paint : EditAction::Erase));
}
BENCHMARK(BM_ScissorsAllSlices)->Unit(benchmark::kMillisecond);

void BM_KeepLargestIsland(benchmark::State& state) {
  Case& c = sharedCase();
  for (auto _ : state) benchmark::DoNotOptimize(keepLargestIsland(*c.seg, c.id));
}
BENCHMARK(BM_KeepLargestIsland)->Unit(benchmark::kMillisecond);

void BM_SurfaceDistanceMap(benchmark::State& state) {
  Case& c = sharedCase();
  auto ref = c.seg->segmentMask(c.id);
  auto moved = vtkSmartPointer<SegmentationNode>::New();
  moved->copyFrom(*c.seg);
  paintBrush(*moved, c.id, {c.centre()[0] + 70, c.centre()[1], c.centre()[2]}, 25, BrushShape::Sphere, {0, 0, 1},
             EditAction::Paint);
  auto seg = moved->segmentMask(c.id);
  for (auto _ : state)
    benchmark::DoNotOptimize(surfaceDistanceMap(seg, c.seg->geometry(), 1, ref, c.seg->geometry(), 1));
}
BENCHMARK(BM_SurfaceDistanceMap)->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace

BENCHMARK_MAIN();
