// Phantom generation time (wall; process CPU of all threads as a counter).
// Run, e.g.:
//   build-phantom/bin/hepatica_bench_phantom --benchmark_repetitions=5 \
//       --benchmark_report_aggregates_only=true
#include <ctime>

#include <benchmark/benchmark.h>

#include "phantom/AbdominalPhantom.h"

namespace {

void generate(benchmark::State& state, std::array<int, 3> size, hepatica::Vec3 spacing) {
  hepatica::PhantomOptions o;
  o.size = size;
  o.spacing = spacing;
  size_t voxels = 0;
  for (auto _ : state) {
    o.seed++;
    // Process CPU time (all threads): wall time alone hides a loaded machine.
    const std::clock_t c0 = std::clock();
    auto ph = hepatica::generatePhantom(o);
    state.counters["processCPU_s"] = double(std::clock() - c0) / CLOCKS_PER_SEC;
    benchmark::DoNotOptimize(ph.ct.GetPointer());
    voxels = size_t(size[0]) * size[1] * size[2];
    state.counters["liverML"] = ph.liverVolumeML;
    state.counters["supersampled%"] = 100.0 * double(ph.supersampledVoxels) / double(voxels);
  }
  state.counters["Mvoxel/s"] =
      benchmark::Counter(double(voxels) * state.iterations() / 1e6, benchmark::Counter::kIsRate);
}

void BM_Phantom256(benchmark::State& s) { generate(s, {256, 256, 256}, {0.8, 0.8, 1.0}); }
void BM_PhantomDefault(benchmark::State& s) { generate(s, {384, 384, 120}, {0.75, 0.75, 2.0}); }
void BM_Phantom512x300(benchmark::State& s) { generate(s, {512, 512, 300}, {0.75, 0.75, 1.0}); }
void BM_Phantom512x500(benchmark::State& s) { generate(s, {512, 512, 500}, {0.75, 0.75, 1.0}); }

} // namespace

BENCHMARK(BM_Phantom256)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_PhantomDefault)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_Phantom512x300)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_Phantom512x500)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
