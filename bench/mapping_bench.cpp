// Spherical conformal map and FLASH speed and quality (docs/mapping.md):
// generated liver-like meshes (deformed geodesic icospheres) of 10k, 50k and
// 200k vertices, per sparse backend; counters carry the quality figures.
#include <benchmark/benchmark.h>

#include "core/mapping/MappingTestMeshes.h"
#include "mapping/FlashMap.h"
#include "mapping/MapQuality.h"
#include "mapping/SphericalConformalMap.h"

using namespace hepatica;

namespace {

const TriMesh& liver(int vertices) {
  static std::map<int, TriMesh> cache;
  auto it = cache.find(vertices);
  if (it == cache.end()) it = cache.emplace(vertices, test::liverLike(test::icosphereFrequency(vertices))).first;
  return it->second;
}

void conformal(benchmark::State& state) {
  const TriMesh& m = liver(int(state.range(0)));
  SphericalConformalOptions o;
  o.backend = SparseBackend(state.range(1));
  SphericalConformalResult r;
  for (auto _ : state) {
    r = sphericalConformalMap(m, o);
    benchmark::DoNotOptimize(r.sphere.data());
  }
  const MapQuality q = evaluateMap(m, r.sphere);
  state.counters["vertices"] = m.vertexCount();
  state.counters["angle_mean_deg"] = q.angleDistortionMean;
  state.counters["angle_sd_deg"] = q.angleDistortionSd;
  state.counters["area_mean"] = q.areaDistortionMean;
  state.counters["flipped"] = q.flippedTriangles;
  for (const auto& [name, s] : r.stageSeconds) state.counters["s_" + name] = s;
  state.SetLabel(toString(o.backend));
}

// Landmarks: extreme vertices along 6 directions; the target is the same
// blob twisted about its long axis, mapped on its own.
void flash(benchmark::State& state) {
  const TriMesh& source = liver(int(state.range(0)));
  TriMesh target = source;
  for (Eigen::Index i = 0; i < target.V.rows(); ++i) {
    const double x = target.V(i, 0), y = target.V(i, 1), z = target.V(i, 2), a = 0.008 * x;
    target.V.row(i) << 1.1 * x, std::cos(a) * y - std::sin(a) * z, std::sin(a) * y + std::cos(a) * z;
  }
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const double dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0.5, 0.5, 0.7}, {-0.3, 0.4, -0.8}};
  std::vector<int> lm;
  Matrix3Xr targets(6, 3);
  for (int k = 0; k < 6; ++k) {
    Eigen::Index a, b;
    const Eigen::Vector3d d = Eigen::Vector3d(dirs[k][0], dirs[k][1], dirs[k][2]).normalized();
    (source.V * d).maxCoeff(&a);
    (target.V * d).maxCoeff(&b);
    lm.push_back(int(a));
    targets.row(k) = s2.sphere.row(b);
  }
  FlashOptions o;
  o.factorReuse.enabled = state.range(1) != 0;
  o.localRepair = state.range(1) == 2;
  FlashResult r;
  for (auto _ : state) {
    r = flashMap(source, s1.sphere, lm, targets, o);
    benchmark::DoNotOptimize(r.sphere.data());
  }
  const MapQuality q = evaluateMap(source, r.sphere);
  state.counters["vertices"] = source.vertexCount();
  state.counters["angle_mean_deg"] = q.angleDistortionMean;
  state.counters["flipped"] = q.flippedTriangles;
  state.counters["mismatch_before"] = r.before.mean;
  state.counters["mismatch_after"] = r.after.mean;
  state.counters["mismatch_after_per_edge"] = r.after.mean / r.after.meanEdgeLength;
  state.counters["iterations"] = r.iterations;
  state.counters["factorizations"] = r.solves.factorizations;
  state.counters["cg_solves"] = r.solves.iterativeSolves;
  state.counters["cg_iterations"] = r.solves.iterations;
  state.counters["cg_max_residual"] = r.solves.maxRelativeResidual;
  state.counters["cpu_factor"] = r.solves.factorSeconds;
  state.counters["cpu_solve"] = r.solves.solveSeconds;
  state.counters["patches"] = r.patches;
  state.counters["largest_patch"] = r.largestPatch;
  state.counters["coarse_vertices"] = r.coarseVertices;
  for (const auto& [name, s] : r.stageCpuSeconds) state.counters["cpu_" + name] = s;
  state.SetLabel(o.localRepair ? "local repair" : o.factorReuse.enabled ? "whole sphere, factor reuse + CG" : "whole sphere, factorise every solve");
}

} // namespace

BENCHMARK(conformal)
    ->ArgsProduct({{10000, 50000, 200000},
                   {int(SparseBackend::Auto), int(SparseBackend::CholmodSupernodal), int(SparseBackend::CholmodSimplicial),
                    int(SparseBackend::EigenLDLT), int(SparseBackend::CholmodTwoThreads)}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime() // CPU of every thread (CHOLMOD's OpenMP workers included)
    ->UseRealTime();
// Second argument: the bijectivity loop on the whole sphere factorising every
// solve (0) or with factor reuse, CG preconditioned by an earlier factor (1);
// 2: local repair on patches (the default).
BENCHMARK(flash)->ArgsProduct({{10000, 50000}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(3);
// 200k, the default only: its local repair does not succeed, the
// coarse-to-fine repair does (the whole-sphere loop took 60-85 s here).
BENCHMARK(flash)->Args({200000, 2})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
