// SLIVER07 metrics on 512 x 512 x 200 masks (0.7 x 0.7 x 1.5 mm): two
// liver-sized ellipsoids (about 2.3 and 2.1 l) offset by a few millimetres.
// Run:
//   build-eval/bin/hepatica_bench_evaluation --benchmark_repetitions=5 \
//       --benchmark_report_aggregates_only=true
#include <array>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "evaluation/SegmentationMetrics.h"

namespace {

constexpr std::array<int, 3> kDims{512, 512, 200};
const hepatica::Vec3 kSpacing{0.7, 0.7, 1.5};

std::vector<std::uint8_t> ellipsoid(const hepatica::Vec3& centre, const hepatica::Vec3& radii) {
  std::vector<std::uint8_t> m(size_t(kDims[0]) * kDims[1] * kDims[2]);
  size_t p = 0;
  for (int k = 0; k < kDims[2]; ++k)
    for (int j = 0; j < kDims[1]; ++j)
      for (int i = 0; i < kDims[0]; ++i, ++p) {
        const double x = (i * kSpacing[0] - centre[0]) / radii[0], y = (j * kSpacing[1] - centre[1]) / radii[1],
                     z = (k * kSpacing[2] - centre[2]) / radii[2];
        m[p] = x * x + y * y + z * z <= 1.0;
      }
  return m;
}

struct Masks {
  std::vector<std::uint8_t> segmentation = ellipsoid({182, 176, 152}, {105, 80, 64});
  std::vector<std::uint8_t> reference = ellipsoid({179, 179, 150}, {100, 82, 62});
};

const Masks& masks() {
  static const Masks m;
  return m;
}

void BM_EvaluateMasks(benchmark::State& state) {
  const Masks& m = masks();
  hepatica::EvaluationOptions options;
  options.threads = int(state.range(0));
  hepatica::SegmentationMetrics r;
  for (auto _ : state) {
    r = hepatica::evaluateMasks(m.segmentation.data(), m.reference.data(), kDims, kSpacing, options);
    benchmark::ClobberMemory();  // (DoNotOptimize(double&) of benchmark 1.7 garbles the value on GCC)
  }
  state.counters["VOE"] = r.voe;
  state.counters["ASD"] = r.asd;
  state.counters["MSD"] = r.msd;
  state.counters["borderVoxels"] = double(r.segmentationBorderVoxels + r.referenceBorderVoxels);
}

} // namespace

BENCHMARK(BM_EvaluateMasks)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
