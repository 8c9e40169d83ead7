// Surface preparation speed (docs/surface.md): repair, smoothing and
// isotropic remeshing of a liver-sized ellipsoid to 12k / 50k / 200k
// vertices, and the whole prepareSurface pipeline on every liver mesh of
// ../shared/data (skipped where absent). Run:
//   build-surf/bin/hepatica_bench_surface --benchmark_min_time=1
#include <filesystem>

#include <benchmark/benchmark.h>
#include <vtkCleanPolyData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkTriangleFilter.h>

#include "io/ModelIO.h"
#include "mesh/SurfacePreparation.h"
#include "scene/ModelNode.h"

namespace {

using namespace hepatica;

/// A liver-sized ellipsoid (150 x 105 x 75 mm) of about 20k vertices.
vtkSmartPointer<vtkPolyData> ellipsoid() {
  vtkNew<vtkSphereSource> s;
  s->SetThetaResolution(200);
  s->SetPhiResolution(100);
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(s->GetOutputPort());
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(tri->GetOutputPort());
  clean->Update();
  TriangleSoup soup = soupFromPolyData(clean->GetOutput());
  for (auto& p : soup.points) p = {p[0] * 150, p[1] * 105, p[2] * 75};
  return polyDataFromSoup(soup);
}

void BM_Repair(benchmark::State& state) {
  auto mesh = ellipsoid();
  for (auto _ : state) benchmark::DoNotOptimize(repairMesh(mesh));
  state.counters["vertices"] = double(mesh->GetNumberOfPoints());
}
BENCHMARK(BM_Repair)->Unit(benchmark::kMillisecond);

void BM_Smooth(benchmark::State& state) {
  auto mesh = ellipsoid();
  SmoothingOptions options;
  options.iterations = int(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(smoothSurface(mesh, options));
}
BENCHMARK(BM_Smooth)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_Remesh(benchmark::State& state) {
  auto mesh = ellipsoid();
  RemeshOptions options;
  options.targetVertices = int(state.range(0));
  RemeshReport report;
  for (auto _ : state) benchmark::DoNotOptimize(remeshIsotropic(mesh, options, &report));
  state.counters["vertices"] = double(report.vertices);
  state.counters["attempts"] = report.attempts;
}
BENCHMARK(BM_Remesh)->Arg(12000)->Arg(50000)->Arg(200000)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_PrepareShared(benchmark::State& state, const std::string& path) {
  auto model = io::readModel(path);
  SurfacePreparationResult r;
  for (auto _ : state) {
    try {
      r = prepareSurface(model->polyData());
    } catch (const std::invalid_argument& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  state.counters["in_vertices"] = double(model->polyData()->GetNumberOfPoints());
  state.counters["vertices"] = double(r.topology.vertices);
  state.counters["holes"] = double(r.repair.holesClosed);
  state.counters["self_int"] = double(r.repair.selfIntersectionsFound);
  state.counters["repair_s"] = r.repair.seconds;
  state.counters["remesh_s"] = r.remesh.seconds;
}

void registerShared() {
  namespace fs = std::filesystem;
  const fs::path root = HEPATICA_SHARED_DATA_DIR;
  for (const char* dir : {"sofa-liver", "sksurgery-liver", "p2ilf-sample", "tsmcn-liver-meshes/3dircadb_obj"}) {
    if (!fs::exists(root / dir)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".obj" || ext == ".vtk" || ext == ".ply") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      if (std::string(dir) == "p2ilf-sample" && f.filename() != "meshGT.obj") continue;
      benchmark::RegisterBenchmark(("BM_Prepare/" + fs::relative(f, root).string()).c_str(), BM_PrepareShared,
                                   f.string())
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
  }
}

} // namespace

int main(int argc, char** argv) {
  registerShared();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
