// Liver segmentation: speed and accuracy (docs/segmentation.md).
//
// Speed (Google Benchmark; a 512x512x200 phantom at 0.7x0.7x1.5 mm, 2 threads):
//   build-seg/bin/hepatica_bench_segmentation --benchmark_filter=BM_
// Accuracy on phantoms (paper preset vs best, 2D vs 3D cut) as a markdown table:
//   build-seg/bin/hepatica_bench_segmentation --accuracy [--quick] [--explain]
// (--explain: after each row, its false positives / negatives by phantom organ
//  and the slice runs that hold them)
// Real CT (TotalSegmentator examples; liver = label 5; seeds placed automatically
// at the two deepest points of the reference liver):
//   build-seg/bin/hepatica_bench_segmentation --totalseg ../shared/data/totalseg-ct [--only NAME] [--params P.json]
//     [--explain] [--png DIR]
// (the label map is resampled onto the CT grid by LPS position; --explain: FP by
//  TotalSegmentator label, liver statistics, the seed models; --png: worst slices)
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <numeric>

#include <nlohmann/json.hpp>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <vtkImageData.h>

#include "evaluation/DistanceTransform.h"
#include "evaluation/SegmentationMetrics.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "phantom/AbdominalPhantom.h"
#include "phantom/PhantomAnatomy.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"
#include "segmentation/RegionGrowingBaseline.h"

using namespace hepatica;

namespace {

struct Case {
  uint64_t seed = 1;
  double noise = 15;
  double sliceMM = 2.0;
  std::array<int, 3> size{384, 384, 120};
  Vec3 spacing{0.75, 0.75, 2.0};
};

/// A case of the accuracy grid: 384 x 384 at 0.75 mm, 240 mm of slices.
Case gridCase(uint64_t seed, double noise, double sliceMM) {
  Case c;
  c.seed = seed;
  c.noise = noise;
  c.sliceMM = sliceMM;
  c.spacing = {0.75, 0.75, sliceMM};
  c.size = {384, 384, int(240.0 / sliceMM)};
  return c;
}

/// The grid case named by argv[at + 1 .. at + 3] (SEED NOISE SLICE_MM).
Case gridCaseFromArgs(char** argv, int at) {
  return gridCase(std::stoull(argv[at + 1]), std::stod(argv[at + 2]), std::stod(argv[at + 3]));
}

bool explainErrors = false;  // --explain: per-organ false positives / negatives of every run

Phantom makePhantom(const Case& c) {
  PhantomOptions o;
  o.seed = c.seed;
  o.noiseSigma = c.noise;
  o.size = c.size;
  o.spacing = c.spacing;
  o.organMap = explainErrors;  // only an extra output: the CT and label are the same
  return generatePhantom(o);
}

Mask referenceMask(const SegmentationNode& seg, const std::array<double, 3>& sp) {
  auto m = seg.segmentMask(seg.segments().at(0).id);
  return maskFromImage(m, sp);
}

SegmentationMetrics evaluate(const Mask& seg, const Mask& ref) {
  return evaluateMasks(seg.data.data(), ref.data.data(), {seg.nx, seg.ny, seg.nz},
                       {seg.spacing[0], seg.spacing[1], seg.spacing[2]});
}

// ------------------------------------------------------------- benchmarks

struct BigPhantom {
  Phantom ph;
  Volume<float> ct;
  BigPhantom() {
    Case c;
    c.size = {512, 512, 200};
    c.spacing = {0.7, 0.7, 1.5};
    ph = makePhantom(c);
    ct = volumeFromNode(*ph.ct);
  }
  static BigPhantom& get() {
    static BigPhantom b;
    return b;
  }
};

void runEndToEnd(benchmark::State& state, LiverSegmentationParameters p) {
  auto& b = BigPhantom::get();
  Mask ref = referenceMask(*b.ph.liverLabel, b.ct.spacing);
  for (auto _ : state) {
    auto r = segmentLiver(*b.ph.ct, b.ph.seeds, p);
    for (const auto& t : r.timings) state.counters[t.stage] = t.seconds;
    auto m = evaluate(r.mask, ref);
    state.counters["VOE%"] = m.voe;
    state.counters["ASDmm"] = m.asd;
    state.counters["graphNodes"] = double(r.graphNodes);
  }
}

void BM_EndToEnd_Best(benchmark::State& s) { runEndToEnd(s, LiverSegmentationParameters::best()); }
void BM_EndToEnd_Paper(benchmark::State& s) { runEndToEnd(s, LiverSegmentationParameters::paper()); }
void BM_EndToEnd_3D6(benchmark::State& s) {
  auto p = LiverSegmentationParameters::best();
  p.graphCut.mode = GraphCutMode::Volume3D;
  p.graphCut.neighbourhood = 6;
  runEndToEnd(s, p);
}

void BM_SeedProbability(benchmark::State& state) {
  auto& b = BigPhantom::get();
  std::vector<std::array<int, 3>> seeds;
  for (const auto& s : b.ph.seeds) {
    auto ijk = b.ph.ct->geometry().physicalToIndex(s);
    seeds.push_back({int(ijk[0] + 0.5), int(ijk[1] + 0.5), int(ijk[2] + 0.5)});
  }
  for (auto _ : state) benchmark::DoNotOptimize(seedProbability(b.ct, seeds, SeedModelParameters{}, 2).data.data());
}

void BM_MRL(benchmark::State& state) {
  Volume<float> p(300, 250, 110, {0.7, 0.7, 1.5});
  for (size_t i = 0; i < p.size(); ++i) p.data[i] = float((i * 2654435761u) % 1000) / 1000.f;
  for (auto _ : state) benchmark::DoNotOptimize(relaxationLabeling(p, MRLParameters{}, 2).data.data());
}

// The default's refinement (docs: seventh round B) alone, on the default
// pipeline's mask before it, of the 512x512x200 phantom.
void BM_BoundaryRefinement(benchmark::State& state) {
  auto& b = BigPhantom::get();
  auto p = LiverSegmentationParameters::best();
  p.computeSurface = false;
  p.refinement.enabled = false;
  const auto r = segmentLiver(*b.ph.ct, b.ph.seeds, p);
  const Volume<float> ct = crop(b.ct, r.voi);
  const Mask start = crop(r.mask, r.voi);
  const RefinementParameters q = LiverSegmentationParameters::best().refinement;
  for (auto _ : state) {
    Mask m = start;
    RefinementInfo info;
    refineBoundary(ct, m, q, 2, &info);
    state.counters["bandVoxels"] = double(info.bandVoxels);
    state.counters["changed"] = double(std::inner_product(m.data.begin(), m.data.end(), start.data.begin(), size_t(0),
                                                          std::plus<>(), std::not_equal_to<>()));
  }
}

} // namespace

BENCHMARK(BM_BoundaryRefinement)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_SeedProbability)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_MRL)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_EndToEnd_Best)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_EndToEnd_Paper)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_EndToEnd_3D6)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// ------------------------------------------------------------- accuracy

namespace {

struct Variant {
  std::string name;
  LiverSegmentationParameters p;
  bool regionGrowing = false;  ///< the ConfidenceConnected baseline instead of the method
};

// The preset with the keys of a JSON file on top (as `hepatica-cli segment --params`).
LiverSegmentationParameters withParams(const LiverSegmentationParameters& base, const char* file) {
  std::ifstream f(file);
  nlohmann::json cur = base;
  cur.merge_patch(nlohmann::json::parse(f));
  return cur.get<LiverSegmentationParameters>();
}

const char* paramsFile = nullptr;  // --params: an extra variant "best + FILE"

struct Outcome {
  Mask mask;
  double seconds = 0;
  double modelGrowth = 0;
  std::vector<SeedGaussian> models;
  AdaptiveModelInfo modelRegion;
};

Outcome runVariant(const Variant& v, const Phantom& ph) {
  if (!v.regionGrowing) {
    auto r = segmentLiver(*ph.ct, ph.seeds, v.p);
    return {std::move(r.mask), r.totalSeconds(), r.modelGrowth, std::move(r.models), r.modelRegion};
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Volume<float> ct = volumeFromNode(*ph.ct);
  std::vector<std::array<int, 3>> seeds;
  for (const auto& s : ph.seeds) {
    const auto ijk = ph.ct->geometry().physicalToIndex(s);
    seeds.push_back({int(std::lround(ijk[0])), int(std::lround(ijk[1])), int(std::lround(ijk[2]))});
  }
  Mask m = regionGrowingBaseline(ct, seeds);
  return {std::move(m), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

std::vector<Variant> variants(const char* only) {
  std::vector<Variant> v;
  auto best = LiverSegmentationParameters::best();
  auto paper = LiverSegmentationParameters::paper();
  v.push_back({"paper (2D, 8-nb)", paper});
  v.push_back({"best", best});
  auto b2 = best;
  b2.graphCut.mode = GraphCutMode::Slice2D;
  b2.graphCut.neighbourhood = 8;
  v.push_back({"best, 2D 8-nb cut", b2});
  auto b3 = best;
  b3.graphCut.mode = GraphCutMode::Volume3D;
  b3.graphCut.neighbourhood = 6;
  v.push_back({"best, 3D 6-nb cut", b3});
  auto nc = best;
  nc.compensateWindow = false;
  v.push_back({"best without window compensation", nc});
  auto nb = best;
  nb.postProcessing.bottleneck = false;
  v.push_back({"best without bottleneck", nb});
  auto na = best;
  na.graphCut.useAnisotropy = false;
  v.push_back({"best with F = 1 (no anisotropy)", na});
  v.push_back({"region growing (ConfidenceConnected + holes)", best, true});
  auto first = best;
  first.postProcessing.seedProtectionMM = -1;
  first.voiStride = 1;
  v.push_back({"first version (best before this round)", first});
  if (paramsFile) v.push_back({std::string("best + ") + paramsFile, withParams(best, paramsFile)});
  if (only) {
    // An exact name selects that variant alone ("best"), else every name containing it;
    // "A|B" selects by A, then by B (old and new side by side on the same phantoms).
    std::vector<Variant> o;
    std::stringstream names(only);
    for (std::string name; std::getline(names, name, '|');) {
      const size_t before = o.size();
      for (auto& x : v)
        if (x.name == name) o.push_back(x);
      if (o.size() == before)
        for (auto& x : v)
          if (x.name.find(name) != std::string::npos) o.push_back(x);
    }
    return o;
  }
  for (auto& x : v) x.p.computeSurface = false;
  return v;
}

// False positives / negatives of `seg` against `ref` attributed to the
// phantom's organ map, largest first ("FP 42k: stomach 11k, ...").
std::string organBreakdown(const Mask& seg, const Mask& ref, const uint8_t* organ) {
  std::map<int, size_t> fp, fn;
  size_t nfp = 0, nfn = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    if (seg.data[i] && !ref.data[i]) ++fp[organ[i]], ++nfp;
    if (!seg.data[i] && ref.data[i]) ++fn[organ[i]], ++nfn;
  }
  auto list = [](const std::map<int, size_t>& m) {
    std::vector<std::pair<size_t, int>> v;
    for (const auto& [k, n] : m) v.push_back({n, k});
    std::sort(v.rbegin(), v.rend());
    std::string s;
    for (const auto& [n, k] : v)
      if (n >= 100) s += " " + std::string(phantom::organName(phantom::Organ(k))) + " " + std::to_string(n);
    return s;
  };
  return "FP " + std::to_string(nfp) + ":" + list(fp) + "; FN " + std::to_string(nfn) + ":" + list(fn);
}

// The same for the slices: runs of consecutive slices with > 500 FN or FP
// voxels ("FN z 67-84 (65k)"), which shows per-slice cuts at a glance.
std::string sliceRuns(const Mask& seg, const Mask& ref) {
  std::string out;
  for (int kind = 0; kind < 2; ++kind) {
    int start = -1;
    size_t sum = 0;
    for (int z = 0; z <= ref.nz; ++z) {
      size_t n = 0;
      if (z < ref.nz)
        for (size_t i = z * ref.sliceSize(); i < (z + 1) * ref.sliceSize(); ++i)
          n += kind == 0 ? (seg.data[i] && !ref.data[i]) : (!seg.data[i] && ref.data[i]);
      if (n > 500) {
        if (start < 0) start = z, sum = 0;
        sum += n;
      } else if (start >= 0) {
        if (sum > 5000)
          out += std::string(kind == 0 ? " FP" : " FN") + " z " + std::to_string(start) + "-" + std::to_string(z - 1) +
                 " (" + std::to_string(sum / 1000) + "k)";
        start = -1;
      }
    }
  }
  return out;
}

uint64_t onlySeed = 0;  // --phantom-seed N: only that phantom seed's nine cases (a grid split over processes)
// The ASD split by what the wrong surface touches (--explain): every border voxel's distance to
// the other border, summed by kind and divided by the pooled border count, so the parts add up to
// the ASD. A segmentation border voxel more than 1 mm off counts, inside the reference (liver left
// out), as "missing in <the tissue it lies in: Liver, Liver vessels, Tumour>", else as the phantom
// organ it lies in; a reference border voxel more than 1 mm off as "missing at <organ>" outside the
// segmentation, else (the segmentation reaches beyond it) as "<organ>", with <organ> the one next to
// it (the most frequent one among its 26 neighbours outside the reference); "<=1mm" the rest.
std::string asdBreakdown(const Mask& seg, const Mask& ref, const uint8_t* organ) {
  const BorderDistances bd = borderDistances(seg.data.data(), ref.data.data(), {seg.nx, seg.ny, seg.nz},
                                             {seg.spacing[0], seg.spacing[1], seg.spacing[2]});
  std::map<std::string, double> part;
  auto neighbourOrgan = [&](const std::array<int, 3>& v) {
    std::map<int, int> count;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (ref.contains(v[0] + dx, v[1] + dy, v[2] + dz)) {
            const size_t j = ref.index(v[0] + dx, v[1] + dy, v[2] + dz);
            if (!ref.data[j]) ++count[organ[j]];
          }
    int best = 0, n = 0;
    for (const auto& [o, c] : count)
      if (c > n) best = o, n = c;
    return best;
  };
  for (const auto& b : bd.segmentationToReference) {
    const size_t i = seg.index(b.ijk[0], b.ijk[1], b.ijk[2]);
    const std::string tissue = phantom::organName(phantom::Organ(organ[i]));
    part[b.mm <= 1.0 ? "<=1mm" : ref.data[i] ? "missing in " + tissue : tissue] += b.mm;
  }
  for (const auto& b : bd.referenceToSegmentation) {
    const size_t i = ref.index(b.ijk[0], b.ijk[1], b.ijk[2]);
    const std::string next = phantom::organName(phantom::Organ(neighbourOrgan(b.ijk)));
    part[b.mm <= 1.0 ? "<=1mm" : !seg.data[i] ? "missing at " + next : next] += b.mm;
  }
  const double n = double(bd.segmentationToReference.size() + bd.referenceToSegmentation.size());
  std::vector<std::pair<double, std::string>> v;
  double total = 0;
  for (const auto& [k, d] : part) v.push_back({d / n, k}), total += d / n;
  std::sort(v.rbegin(), v.rend());
  char buf[96];
  std::snprintf(buf, sizeof buf, "; ASD %.2f =", total);
  std::string out = buf;
  for (const auto& [d, k] : v)
    if (d >= 0.005) {
      std::snprintf(buf, sizeof buf, " %s %.2f,", k.c_str(), d);
      out += buf;
    }
  return out;
}

// "; region mu 100.2 +- 6.3; models mu 108.1 +- 2.9 sd 10.2 +- 1.1, ...": what the seed models
// and the adaptive model's region saw (the mu deviations after meanSpreadFromRegion).
std::string modelSummary(const std::vector<SeedGaussian>& models, const AdaptiveModelInfo& region) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "; region mu %.1f +- %.1f; models", region.regionMeanMedian, region.regionMeanSpread);
  std::string s = buf;
  for (const auto& m : models) {
    std::snprintf(buf, sizeof buf, " mu %.1f +- %.1f sd %.1f +- %.1f,", m.mean[0], std::sqrt(m.covariance[0]),
                  m.mean[1], std::sqrt(m.covariance[3]));
    s += buf;
  }
  return s;
}

int accuracy(bool quick, const char* only) {
  std::vector<Case> cases;
  for (uint64_t seed : {1, 2, 3})
    for (double noise : {10.0, 20.0, 30.0})
      for (double dz : {1.0, 2.0, 3.0}) {
        const Case c = gridCase(seed, noise, dz);
        if (quick && !(dz == 2.0 && (noise == 20.0 || seed == 1))) continue;
        if (onlySeed && seed != onlySeed) continue;
        cases.push_back(c);
      }
  auto vs = variants(only);
  if (quick && !only) {
    std::vector<Variant> q;
    for (auto& x : vs)
      if (x.name == "paper (2D, 8-nb)" || x.name == "best" || x.name.rfind("region growing", 0) == 0 ||
          x.name.rfind("first version", 0) == 0 || x.name.rfind("best + ", 0) == 0)
        q.push_back(x);
    vs = q;
  }
  for (auto& v : vs) v.p.computeSurface = false;
  std::printf("| variant | phantom seed | noise HU | slice mm | VOE %% | RVD %% | ASD mm | RMSD mm | MSD mm | score | time s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::vector<SegmentationMetrics>> all(vs.size());
  std::vector<double> times(vs.size(), 0);
  for (const auto& c : cases) {
    Phantom ph = makePhantom(c);
    const Mask ref = referenceMask(*ph.liverLabel, {c.spacing[0], c.spacing[1], c.spacing[2]});
    for (size_t k = 0; k < vs.size(); ++k) {
      const Outcome r = runVariant(vs[k], ph);
      const auto m = evaluate(r.mask, ref);
      all[k].push_back(m);
      times[k] += r.seconds;
      std::printf("| %s | %llu | %.0f | %.0f | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f | %.2f |\n", vs[k].name.c_str(),
                  (unsigned long long)c.seed, c.noise, c.sliceMM, m.voe, m.rvd, m.asd, m.rmsd, m.msd, m.scores.total,
                  r.seconds);
      if (explainErrors && ph.organs)
        std::printf("    explain: %s;%s; adaptive model growth %.2f%s%s\n",
                    organBreakdown(r.mask, ref, static_cast<const uint8_t*>(ph.organs->layer(0)->GetScalarPointer())).c_str(),
                    sliceRuns(r.mask, ref).c_str(), r.modelGrowth, modelSummary(r.models, r.modelRegion).c_str(),
                    asdBreakdown(r.mask, ref, static_cast<const uint8_t*>(ph.organs->layer(0)->GetScalarPointer())).c_str());
      std::fflush(stdout);
    }
  }
  std::printf("\n| variant | cases | VOE %% | RVD %% | ASD mm | RMSD mm | MSD mm | score | mean time s |\n|---|---|---|---|---|---|---|---|---|\n");
  for (size_t k = 0; k < vs.size(); ++k) {
    double s[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& m : all[k]) {
      s[0] += m.voe, s[1] += m.rvd, s[2] += m.asd, s[3] += m.rmsd, s[4] += m.msd, s[5] += m.scores.total;
    }
    const double n = double(all[k].size());
    std::printf("| %s | %zu | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f | %.2f |\n", vs[k].name.c_str(), all[k].size(),
                s[0] / n, s[1] / n, s[2] / n, s[3] / n, s[4] / n, s[5] / n, times[k] / n);
  }
  return 0;
}

// Two deepest liver voxels (by repeated 3D erosion), one per half along x:
// where a user would click inside the right and left lobe.
std::vector<Vec3> automaticSeeds(const Mask& liver, const ImageGeometry& g) {
  std::vector<Vec3> seeds;
  int xs = 0;
  size_t n = 0;
  for (int z = 0; z < liver.nz; ++z)
    for (int y = 0; y < liver.ny; ++y)
      for (int x = 0; x < liver.nx; ++x)
        if (liver.at(x, y, z)) xs += x, ++n;
  if (n == 0) return seeds;
  const int midX = int(xs / long(n));
  for (int half = 0; half < 2; ++half) {
    Mask m = liver;
    for (int z = 0; z < m.nz; ++z)
      for (int y = 0; y < m.ny; ++y)
        for (int x = 0; x < m.nx; ++x)
          if ((half == 0) != (x < midX)) m.at(x, y, z) = 0;
    std::array<int, 3> last{-1, -1, -1};
    for (;;) {
      Mask e = m;
      bool any = false;
      for (int z = 0; z < m.nz; ++z)
        for (int y = 0; y < m.ny; ++y)
          for (int x = 0; x < m.nx; ++x) {
            if (!m.at(x, y, z)) continue;
            last = {x, y, z};
            const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
            for (const auto& o : d)
              if (!m.contains(x + o[0], y + o[1], z + o[2]) || !m.at(x + o[0], y + o[1], z + o[2])) {
                e.at(x, y, z) = 0;
                break;
              }
            any = any || e.at(x, y, z);
          }
      if (!any) break;
      m = std::move(e);
    }
    if (last[0] >= 0) seeds.push_back(g.indexToPhysical({double(last[0]), double(last[1]), double(last[2])}));
  }
  return seeds;
}

const char* pngDir = nullptr;  // --png DIR: overlays of the worst slices (--diagnose, --totalseg)

void writeErrorSlices(const Volume<float>& ct, const Mask& seg, const Mask& ref, const std::string& dir,
                      const std::string& prefix = "slice", bool printCounts = true);

// TotalSegmentator label names of the structures next to the liver (the rest by number).
std::string totalSegName(int label) {
  static const std::map<int, const char*> names = {
      {0, "background"}, {1, "spleen"}, {2, "kidney_right"}, {3, "kidney_left"}, {4, "gallbladder"},
      {5, "liver"}, {6, "stomach"}, {7, "pancreas"}, {8, "adrenal_right"}, {9, "adrenal_left"},
      {18, "small_bowel"}, {19, "duodenum"}, {20, "colon"}, {52, "aorta"}, {63, "ivc"},
      {64, "portal_splenic_vein"}, {86, "autochthon_left"}, {87, "autochthon_right"}};
  auto it = names.find(label);
  return it != names.end() ? it->second : "label" + std::to_string(label);
}

// False positives of `seg` by the reference's multi-label map (which organ the
// leak went into), largest first.
std::string labelBreakdown(const Mask& seg, const Mask& ref, const Volume<float>& labels) {
  std::map<int, size_t> fp;
  size_t nfp = 0, nfn = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    if (seg.data[i] && !ref.data[i]) ++fp[int(labels.data[i])], ++nfp;
    if (!seg.data[i] && ref.data[i]) ++nfn;
  }
  std::vector<std::pair<size_t, int>> v;
  for (const auto& [k, n] : fp) v.push_back({n, k});
  std::sort(v.rbegin(), v.rend());
  std::string s = "FP " + std::to_string(nfp) + ":";
  for (size_t k = 0; k < v.size() && k < 8; ++k) s += " " + totalSegName(v[k].second) + " " + std::to_string(v[k].first);
  return s + "; FN " + std::to_string(nfn);
}

// `labels` resampled (nearest voxel by LPS position) onto the grid of `ct`; 0 outside.
Volume<float> labelsOnGrid(const VolumeNode& labels, const VolumeNode& ct) {
  const Volume<float> src = volumeFromNode(labels);
  const Volume<float> grid = volumeFromNode(ct);
  Volume<float> out(grid.nx, grid.ny, grid.nz, grid.spacing, 0.f);
  const ImageGeometry& gs = labels.geometry();
  const ImageGeometry& gc = ct.geometry();
  for (int z = 0; z < out.nz; ++z)
    for (int y = 0; y < out.ny; ++y)
      for (int x = 0; x < out.nx; ++x) {
        const Vec3 ijk = gs.physicalToIndex(gc.indexToPhysical({double(x), double(y), double(z)}));
        const int i = int(std::lround(ijk[0])), j = int(std::lround(ijk[1])), k = int(std::lround(ijk[2]));
        if (src.contains(i, j, k)) out.at(x, y, z) = src.at(i, j, k);
      }
  return out;
}

// What the seed model sees on a real CT: percentiles of the window mean and
// deviation over the reference liver, and every seed's Gaussian.
void printLiverStatistics(const Volume<float>& ct, const Mask& ref, const std::vector<Vec3>& seedsLPS,
                          const ImageGeometry& g) {
  const SeedModelParameters sp = LiverSegmentationParameters::best().seedModel;
  const LocalStatistics st = localStatistics(ct, sp.window, 2);
  std::vector<float> mu, sd, raw;
  for (size_t i = 0; i < ref.size(); ++i)
    if (ref.data[i]) mu.push_back(st.mean.data[i]), sd.push_back(st.stddev.data[i]), raw.push_back(ct.data[i]);
  auto pct = [](std::vector<float> v, double q) {
    if (v.empty()) return 0.f;
    auto it = v.begin() + std::ptrdiff_t(q * double(v.size() - 1));
    std::nth_element(v.begin(), it, v.end());
    return *it;
  };
  for (const auto* v : {&raw, &mu, &sd})
    std::printf("    liver %s: p5 %.1f p25 %.1f p50 %.1f p75 %.1f p95 %.1f\n",
                v == &raw ? "HU" : v == &mu ? "window mean" : "window sd", pct(*v, 0.05), pct(*v, 0.25), pct(*v, 0.5),
                pct(*v, 0.75), pct(*v, 0.95));
  for (const auto& s : seedsLPS) {
    const Vec3 ijk = g.physicalToIndex(s);
    const std::array<int, 3> v{int(std::lround(ijk[0])), int(std::lround(ijk[1])), int(std::lround(ijk[2]))};
    const SeedGaussian m = fitSeedGaussian(st, v, sp);
    std::printf("    seed (%d %d %d): mean mu %.1f sd %.1f, std of mu %.2f, of sd %.2f, corr %.2f\n", v[0], v[1], v[2],
                m.mean[0], m.mean[1], std::sqrt(m.covariance[0]), std::sqrt(m.covariance[3]),
                m.covariance[1] / std::sqrt(m.covariance[0] * m.covariance[3]));
  }
}

int totalseg(const std::string& dir, const char* only) {
  struct Pair {
    std::string ct, seg;
  };
  const std::vector<Pair> pairs = {{"example_ct_sm.nii.gz", "example_seg.nii.gz"},
                                   {"example_ct.nii.gz", "example_seg_fast_force_split.nii.gz"},
                                   {"example_ct_dicom", "example_seg_dicom.nii.gz"}};
  std::printf("| CT | reference | variant | VOE %% | RVD %% | ASD mm | RMSD mm | MSD mm | score | time s |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& pr : pairs) {
    try {
      auto ct = io::readVolume(dir + "/" + pr.ct);
      // The label map by physical position: the DICOM series and its NIfTI
      // map store y in opposite orders (same extent), so indices differ.
      const Volume<float> labels = labelsOnGrid(*io::readVolume(dir + "/" + pr.seg), *ct);
      Mask ref(labels.nx, labels.ny, labels.nz, labels.spacing, 0);
      for (size_t i = 0; i < ref.size(); ++i) ref.data[i] = labels.data[i] == 5.f;
      auto seeds = automaticSeeds(ref, ct->geometry());
      const Volume<float> ctVolume = (explainErrors || pngDir) ? volumeFromNode(*ct) : Volume<float>();
      if (explainErrors) printLiverStatistics(ctVolume, ref, seeds, ct->geometry());
      int variantIndex = -1;
      for (auto& v : variants(only)) {
        ++variantIndex;
        if (!only && (v.name.find("without") != std::string::npos || v.name.find("F = 1") != std::string::npos ||
                      v.regionGrowing))
          continue;
        v.p.computeSurface = false;
        try {
          auto r = segmentLiver(*ct, seeds, v.p);
          auto m = evaluate(r.mask, ref);
          std::printf("| %s | %s | %s | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f | %.2f |\n", pr.ct.c_str(),
                      pr.seg.c_str(), v.name.c_str(), m.voe, m.rvd, m.asd, m.rmsd, m.msd, m.scores.total,
                      r.totalSeconds());
          if (explainErrors && labels.sameGrid(r.mask)) {
            std::printf("    explain: %s\n", labelBreakdown(r.mask, ref, labels).c_str());
            if (v.p.adaptiveModel.enabled)
              std::printf("    adaptive model: region growth %.2f, window mean %.1f +- %.1f\n", r.modelGrowth,
                          r.modelRegion.regionMeanMedian, r.modelRegion.regionMeanSpread);
            for (const auto& m : r.models)
              std::printf("    model: mu %.1f +- %.1f, sigma %.1f +- %.1f\n", m.mean[0], std::sqrt(m.covariance[0]),
                          m.mean[1], std::sqrt(m.covariance[3]));
          }
          if (pngDir)
            writeErrorSlices(ctVolume, r.mask, ref, pngDir,
                             pr.ct.substr(0, pr.ct.find('.')) + "_v" + std::to_string(variantIndex) + "_", false);
        } catch (const std::exception& e) {
          std::printf("| %s | %s | %s | error: %s |\n", pr.ct.c_str(), pr.seg.c_str(), v.name.c_str(), e.what());
        }
        std::fflush(stdout);
      }
    } catch (const std::exception& e) {
      std::printf("| %s | %s | cannot read: %s |\n", pr.ct.c_str(), pr.seg.c_str(), e.what());
    }
  }
  return 0;
}

// Per-slice error counts and PNGs (grey CT, red = false positive, blue =
// false negative, green = reference border) of the worst slices.
void writeErrorSlices(const Volume<float>& ct, const Mask& seg, const Mask& ref, const std::string& dir,
                      const std::string& prefix, bool printCounts) {
  std::vector<std::pair<size_t, int>> err;
  for (int z = 0; z < ct.nz; ++z) {
    size_t fp = 0, fn = 0;
    for (size_t i = z * ct.sliceSize(); i < (z + 1) * ct.sliceSize(); ++i) {
      fp += seg.data[i] && !ref.data[i];
      fn += !seg.data[i] && ref.data[i];
    }
    if (printCounts && fp + fn > 0) std::printf("z %d fp %zu fn %zu\n", z, fp, fn);
    err.push_back({fp + fn, z});
  }
  std::sort(err.rbegin(), err.rend());
  for (int k = 0; k < 6 && k < int(err.size()); ++k) {
    const int z = err[size_t(k)].second;
    const int up = std::max(1, 384 / std::max(ct.nx, ct.ny));  // small (3 mm) CTs are drawn larger
    auto img = vtkSmartPointer<vtkImageData>::New();
    img->SetDimensions(ct.nx * up, ct.ny * up, 1);
    img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* px = static_cast<uint8_t*>(img->GetScalarPointer());
    for (int y = 0; y < ct.ny; ++y)
      for (int x = 0; x < ct.nx; ++x) {
        const size_t i = ct.index(x, y, z);
        const uint8_t g = uint8_t(std::clamp((ct.data[i] + 60.f) * 255.f / 300.f, 0.f, 255.f));
        uint8_t c[3] = {g, g, g};
        if (seg.data[i] && !ref.data[i]) c[0] = 255, c[1] = 0, c[2] = 0;
        if (!seg.data[i] && ref.data[i]) c[0] = 0, c[1] = 0, c[2] = 255;
        if (seg.data[i] && ref.data[i]) c[0] = g / 2, c[1] = uint8_t(std::min(255, g / 2 + 60)), c[2] = g / 2;
        // PNG rows run top-down; flip so anterior (small y) is at the top.
        for (int v = 0; v < up; ++v)
          for (int u = 0; u < up; ++u)
            std::copy(c, c + 3, px + 3 * ((size_t(ct.ny - 1 - y) * up + v) * ct.nx * up + size_t(x) * up + u));
      }
    auto w = vtkSmartPointer<vtkPNGWriter>::New();
    w->SetInputData(img);
    w->SetFileName((dir + "/" + prefix + std::to_string(z) + ".png").c_str());
    w->Write();
  }
}

// Error attribution on one phantom (generated with the organ map): false
// positives and false negatives per phantom organ, so each change can be
// traced to the anatomy it fixes or breaks.
//   --diagnose SEED NOISE SLICE_MM [--params P.json] [--preset paper]
int diagnose(int argc, char** argv, int at) {
  const Case c = gridCaseFromArgs(argv, at);
  auto p = LiverSegmentationParameters::best();
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--preset") && !std::strcmp(argv[i + 1], "paper")) p = LiverSegmentationParameters::paper();
  }
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--params")) {
      std::ifstream f(argv[i + 1]);
      nlohmann::json j = nlohmann::json::parse(f);
      nlohmann::json cur = p;
      cur.merge_patch(j);
      p = cur.get<LiverSegmentationParameters>();
    }
  p.computeSurface = false;
  PhantomOptions o;
  o.seed = c.seed;
  o.noiseSigma = c.noise;
  o.size = c.size;
  o.spacing = c.spacing;
  o.organMap = true;
  Phantom ph = generatePhantom(o);
  const Mask ref = referenceMask(*ph.liverLabel, {c.spacing[0], c.spacing[1], c.spacing[2]});
  const uint8_t* organ = static_cast<const uint8_t*>(ph.organs->layer(0)->GetScalarPointer());
  auto r = segmentLiver(*ph.ct, ph.seeds, p);
  const auto m = evaluate(r.mask, ref);
  std::printf("VOE %.2f RVD %.2f ASD %.2f RMSD %.2f MSD %.1f score %.1f time %.2f s delta %.1f\n", m.voe, m.rvd, m.asd,
              m.rmsd, m.msd, m.scores.total, r.totalSeconds(), r.noiseSigma);
  if (p.adaptiveModel.enabled)
    std::printf("adaptive model: region growth %.2f, window mean %.1f +- %.1f\n", r.modelGrowth,
                r.modelRegion.regionMeanMedian, r.modelRegion.regionMeanSpread);
  for (const auto& g : r.models)
    std::printf("model: mu %.1f +- %.1f, sigma %.1f +- %.1f\n", g.mean[0], std::sqrt(g.covariance[0]), g.mean[1],
                std::sqrt(g.covariance[3]));
  std::map<int, size_t> fp, fn;
  size_t nfp = 0, nfn = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    if (r.mask.data[i] && !ref.data[i]) ++fp[organ[i]], ++nfp;
    if (!r.mask.data[i] && ref.data[i]) ++fn[organ[i]], ++nfn;
  }
  std::printf("FP %zu:", nfp);
  for (auto& [k, v] : fp) std::printf(" %s %zu", phantom::organName(phantom::Organ(k)), v);
  std::printf("\nFN %zu:", nfn);
  for (auto& [k, v] : fn) std::printf(" %s %zu", phantom::organName(phantom::Organ(k)), v);
  std::printf("\n%s\n", asdBreakdown(r.mask, ref, organ).c_str() + 2);
  for (const auto& t : r.timings) std::printf("  %s %.2f s\n", t.stage.c_str(), t.seconds);
  const Volume<float> ct = volumeFromNode(*ph.ct);
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--png")) writeErrorSlices(ct, r.mask, ref, argv[i + 1]);
  return 0;
}

// Where the kidney contact's surface error is made (docs: session 10): on one
// phantom, the graph cut, the post-processing (best without the refinement)
// and the final mask, each with its ASD split into the kidney taken (border
// voxels of the segmentation in the kidney) and the liver lost near the kidney
// (border voxels of the reference within 10 mm of it that the segmentation
// misses, and segmentation border voxels more than 1 mm inside the liver there).
//   --contact SEED NOISE SLICE_MM [--params P.json]
int contact(int argc, char** argv, int at) {
  const Case c = gridCaseFromArgs(argv, at);
  auto p = paramsFile ? withParams(LiverSegmentationParameters::best(), paramsFile) : LiverSegmentationParameters::best();
  (void)argc;
  p.computeSurface = false;
  explainErrors = true;
  Phantom ph = makePhantom(c);
  const Mask ref = referenceMask(*ph.liverLabel, {c.spacing[0], c.spacing[1], c.spacing[2]});
  const uint8_t* organ = static_cast<const uint8_t*>(ph.organs->layer(0)->GetScalarPointer());
  auto keep = p;
  keep.keepIntermediateMaps = true;
  auto r = segmentLiver(*ph.ct, ph.seeds, keep);
  Mask cut(ref.nx, ref.ny, ref.nz, ref.spacing, 0);
  paste(r.graphCut, r.voi, cut);
  auto noRefine = p;
  noRefine.refinement.enabled = false;
  const Mask post = segmentLiver(*ph.ct, ph.seeds, noRefine).mask;
  ByteMask kidney(ref.size());
  for (size_t i = 0; i < ref.size(); ++i) kidney[i] = organ[i] == uint8_t(phantom::Organ::Kidney);
  VoxelBuffer kd;
  squaredDistanceTransform(kidney, {ref.nx, ref.ny, ref.nz}, {ref.spacing[0], ref.spacing[1], ref.spacing[2]}, 2, kd);
  const std::pair<const char*, const Mask*> stages[] = {{"graph cut", &cut}, {"post-processing", &post}, {"final", &r.mask}};
  for (const auto& [name, seg] : stages) {
    const auto m = evaluate(*seg, ref);
    const auto bd = borderDistances(seg->data.data(), ref.data.data(), {ref.nx, ref.ny, ref.nz},
                                    {ref.spacing[0], ref.spacing[1], ref.spacing[2]});
    const double n = double(bd.segmentationToReference.size() + bd.referenceToSegmentation.size());
    double taken = 0, lostIn = 0, lostRef = 0, zLo = 1e9, zHi = -1;
    for (const auto& b : bd.segmentationToReference) {
      const size_t i = ref.index(b.ijk[0], b.ijk[1], b.ijk[2]);
      if (kidney[i]) taken += b.mm, zLo = std::min(zLo, double(b.ijk[2])), zHi = std::max(zHi, double(b.ijk[2]));
      else if (ref.data[i] && b.mm > 1 && kd[i] < 100) lostIn += b.mm;
    }
    for (const auto& b : bd.referenceToSegmentation) {
      const size_t i = ref.index(b.ijk[0], b.ijk[1], b.ijk[2]);
      if (!seg->data[i] && kd[i] < 100) lostRef += b.mm;
    }
    size_t fpKidney = 0, fnNear = 0, fpNear = 0;
    for (size_t i = 0; i < ref.size(); ++i) {
      fpKidney += seg->data[i] && kidney[i];
      fnNear += !seg->data[i] && ref.data[i] && kd[i] < 100;
      fpNear += seg->data[i] && !ref.data[i] && !kidney[i] && kd[i] < 100;
    }
    std::printf("%-16s VOE %.2f ASD %.3f | kidney taken %.3f mm (%zu vox, z %g-%g); near the kidney: liver lost %.3f + %.3f mm "
                "(%zu vox), other FP %zu vox\n",
                name, m.voe, m.asd, taken / n, fpKidney, zLo, zHi, lostRef / n, lostIn / n, fnNear, fpNear);
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  bool quick = false;
  const char* only = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    if (!std::strcmp(argv[i], "--explain")) explainErrors = true;
    if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[i + 1];
    if (!std::strcmp(argv[i], "--params") && i + 1 < argc) paramsFile = argv[i + 1];
    if (!std::strcmp(argv[i], "--png") && i + 1 < argc) pngDir = argv[i + 1];
    if (!std::strcmp(argv[i], "--phantom-seed") && i + 1 < argc) onlySeed = std::stoull(argv[i + 1]);
  }
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--accuracy")) return accuracy(quick, only);
    if (!std::strcmp(argv[i], "--totalseg") && i + 1 < argc) return totalseg(argv[i + 1], only);
    if (!std::strcmp(argv[i], "--diagnose") && i + 3 < argc) return diagnose(argc, argv, i);
    if (!std::strcmp(argv[i], "--contact") && i + 3 < argc) return contact(argc, argv, i);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
