// Spherical conformal map speed and quality on the liver meshes of
// ../shared/data, each prepared as a user would (prepareSurface: repair,
// isotropic remeshing to 10,671 (the size of the reference's 10k mesh) /
// 12k / 50k / 200k vertices; docs/mapping.md,
// "Acceptance (session 6)"). The preparation runs once per mesh and size,
// outside the timing; meshes that cannot be prepared are skipped with the reason.
//
//   shared_liver_mapping_bench [--benchmark_filter=.../12000] [google benchmark flags]
#include <filesystem>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "io/ModelIO.h"
#include "mapping/MapQuality.h"
#include "mapping/SphericalConformalMap.h"
#include "mapping/TriMesh.h"
#include "mesh/SurfacePreparation.h"
#include "scene/ModelNode.h"

using namespace hepatica;

namespace {

namespace fs = std::filesystem;

const char* const kLivers[] = {"sofa-liver/liver.vtk", "sksurgery-liver/patient_liver_models/liver.vtk",
                               "p2ilf-sample/meshGT.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj"};

struct Prepared {
  TriMesh mesh;
  std::string skipped; // why there is no mesh
};

const Prepared& prepared(int liver, int vertices) {
  static std::map<std::pair<int, int>, Prepared> cache;
  auto it = cache.find({liver, vertices});
  if (it != cache.end()) return it->second;
  Prepared p;
  const fs::path path = fs::path(HEPATICA_SHARED_DATA_DIR) / kLivers[liver];
  if (!fs::exists(path)) {
    p.skipped = path.string() + " is absent";
  } else {
    try {
      SurfacePreparationOptions o;
      o.remeshOptions.targetVertices = vertices;
      p.mesh = fromPolyData(prepareSurface(io::readModel(path.string())->polyData(), o).mesh);
    } catch (const std::exception& e) {
      p.skipped = e.what();
    }
  }
  return cache.emplace(std::make_pair(liver, vertices), std::move(p)).first->second;
}

void conformal(benchmark::State& state) {
  const int liver = int(state.range(0));
  const Prepared& p = prepared(liver, int(state.range(1)));
  if (!p.skipped.empty()) return state.SkipWithError(p.skipped.c_str());
  SphericalConformalOptions o;
  o.requireBijective = false;
  SphericalConformalResult r;
  for (auto _ : state) {
    r = sphericalConformalMap(p.mesh, o);
    benchmark::DoNotOptimize(r.sphere.data());
  }
  const MapQuality q = evaluateMap(p.mesh, r.sphere);
  state.counters["vertices"] = p.mesh.vertexCount();
  state.counters["angle_mean_deg"] = q.angleDistortionMean;
  state.counters["angle_sd_deg"] = q.angleDistortionSd;
  state.counters["area_mean"] = q.areaDistortionMean;
  state.counters["flipped"] = q.flippedTriangles;
  for (const auto& [stage, seconds] : r.stageSeconds) state.counters["ms_" + stage] = 1e3 * seconds;
  state.SetLabel(kLivers[liver]);
}

} // namespace

BENCHMARK(conformal)
    ->ArgsProduct({{0, 1, 2, 3}, {10671, 12000, 50000, 200000}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

BENCHMARK_MAIN();
