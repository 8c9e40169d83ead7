// The bendable resection surface while a handle is dragged (docs/resection.md,
// "Resection module"): what each mouse move costs before the views redraw.
//   BM_SurfaceThroughHandles/N   the spline through N x N handles
//   BM_SurfaceMesh/R             the model: R x R samples, clipped to the liver's box
//   BM_DragStep/N                one handle move in the Resection logic (the
//                                scene observer's rebuild: spline, mesh, undo
//                                snapshot of the model) on a 12k-vertex liver
// Run: build-gui/bin/resection_surface_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "ResectionLogic.h"
#include "core/mapping/MappingTestMeshes.h"
#include "resection/BendableResectionSurface.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"

using namespace hepatica;

namespace {

const TriMesh& liver12k() {
  static const TriMesh m = test::ellipsoid(35, 100, 70, 60); // 12252 vertices
  return m;
}

std::vector<Vec3> bentHandles(int n) {
  std::vector<Vec3> h = handleGridOnPlane({{0, 0, 0}, {1, 0, 0}}, liver12k(), n);
  h[size_t(n * n / 2)][0] += 20;
  return h;
}

void BM_SurfaceThroughHandles(benchmark::State& state) {
  const std::vector<Vec3> h = bentHandles(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ResectionSurface::throughPoints(h, {1, 0, 0}));
}

void BM_SurfaceMesh(benchmark::State& state) {
  const ResectionSurface s = ResectionSurface::throughPoints(bentHandles(3), {1, 0, 0});
  const Bounds box{-100, 100, -70, 70, -60, 60};
  for (auto _ : state) benchmark::DoNotOptimize(resectionSurfaceMesh(s, box, int(state.range(0))));
}

void BM_DragStep(benchmark::State& state) {
  auto scene = vtkSmartPointer<Scene>::New();
  auto* liver = scene->addNew<ModelNode>("Liver");
  liver->setPolyData(toPolyData(liver12k()));
  ResectionLogic logic(scene);
  const SurfaceNodes ids = logic.newResectionSurface(liver->id(), {}, int(state.range(0)));
  auto* handles = MarkupsNode::SafeDownCast(scene->nodeByID(ids.handlesID));
  const int centre = handles->pointCount() / 2;
  Vec3 p = handles->point(centre).position;
  scene->undoStack().beginStep("Move control point"); // as a view's drag
  scene->undoStack().saveState(handles);
  double step = 0.5;
  for (auto _ : state) {
    p[0] += step;
    if (std::abs(p[0]) > 30) step = -step;
    handles->setPointPosition(centre, p); // the observer rebuilds the model
  }
  scene->undoStack().endStep();
  state.counters["model_triangles"] = double(ModelNode::SafeDownCast(scene->nodeByID(ids.modelID))->polyData()->GetNumberOfPolys());
}

} // namespace

BENCHMARK(BM_SurfaceThroughHandles)->Arg(3)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SurfaceMesh)->Arg(32)->Arg(48)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DragStep)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
