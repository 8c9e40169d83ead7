// Hepatectomy planning speed (docs/resection.md): functional segments and
// volumes on a 512 x 512 x 200 label (0.7 x 0.7 x 1.0 mm, the synthetic
// liver of the tests), vessel skeletons and branch naming, the whole plan,
// surface shortest paths on a 12k-vertex sphere, and the whole plan on the
// sksurgery patient (skipped where ../shared/data is absent). Run:
//   build-surf/bin/hepatica_bench_resection --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <filesystem>

#include <benchmark/benchmark.h>
#include <vtkPolyData.h>

#include "core/mapping/MappingTestMeshes.h"
#include "core/resection/SyntheticLiver.h"
#include "io/ModelIO.h"
#include "resection/HepatectomyPlan.h"
#include "resection/SurfaceGeodesic.h"
#include "resection/projection/CurveProjection.h"
#include "scene/ModelNode.h"

namespace {

using namespace hepatica;

const test::SyntheticLiver& bigLiver() {
  static const test::SyntheticLiver s = [] {
    PlacedMask grid;
    grid.geometry.origin = {-179, -179, -100};
    grid.geometry.spacing = {0.7, 0.7, 1.0};
    grid.mask = Mask(512, 512, 200, grid.geometry.spacing, 0);
    return test::makeSyntheticLiverOn(grid);
  }();
  return s;
}

struct Trees {
  PortalBranches portal;
  HepaticVeins hepatic;
};

const Trees& trees() {
  static const Trees t = [] {
    const auto& s = bigLiver();
    Trees out;
    VesselSkeleton p = skeletonizeVessels({s.portal, s.liver.geometry}, "portal").skeleton;
    const auto inside = insideFlags(p, s.liver);
    out.portal = identifyPortalBranches(std::move(p), inside);
    out.hepatic = identifyHepaticVeins(skeletonizeVessels({s.hepatic, s.liver.geometry}, "hepatic").skeleton);
    return out;
  }();
  return t;
}

void segments(benchmark::State& state, SegmentMethod method) {
  const auto& s = bigLiver();
  const Trees& t = trees();
  SegmentOptions o;
  o.method = method;
  for (auto _ : state) benchmark::DoNotOptimize(computeFunctionalSegments(s.liver, t.portal, t.hepatic, o));
  state.counters["liver_voxels"] = double(countNonZero(s.liver.mask));
}
void BM_SegmentsPlanar512(benchmark::State& state) { segments(state, SegmentMethod::Planar); }
void BM_SegmentsTerritory512(benchmark::State& state) { segments(state, SegmentMethod::Territory); }

void BM_SkeletonsAndBranches512(benchmark::State& state) {
  const auto& s = bigLiver();
  for (auto _ : state) {
    VesselSkeleton p = skeletonizeVessels({s.portal, s.liver.geometry}, "portal").skeleton;
    const auto inside = insideFlags(p, s.liver);
    benchmark::DoNotOptimize(identifyPortalBranches(std::move(p), inside));
    benchmark::DoNotOptimize(identifyHepaticVeins(skeletonizeVessels({s.hepatic, s.liver.geometry}, "hepatic").skeleton));
  }
}

void BM_WholePlan512(benchmark::State& state) {
  const auto& s = bigLiver();
  HepatectomyInputs in{s.liver, s.portal, s.hepatic, nullptr};
  for (auto _ : state) benchmark::DoNotOptimize(planHepatectomy(in));
}

void BM_SurfacePath12k(benchmark::State& state) {
  TriMesh m = test::icosphere(35); // 12252 vertices
  m.V *= 80.0;
  const SurfaceGraph g(m);
  for (auto _ : state) benchmark::DoNotOptimize(g.shortestPath({80, 0, 0}, {-56.6, 56.6, 0}));
}

/// Five 100-point curves projected between two 12k-vertex livers once their correspondence exists.
void BM_ProjectFiveCurves12k(benchmark::State& state) {
  const TriMesh source = test::ellipsoid(35, 80, 60, 45), target = test::ellipsoid(34, 85, 58, 44);
  std::vector<int> ls, lt;
  for (int a = 0; a < 3; ++a)
    for (const TriMesh* m : {&source, &target}) {
      Eigen::Index lo, hi;
      m->V.col(a).minCoeff(&lo);
      m->V.col(a).maxCoeff(&hi);
      (m == &source ? ls : lt).push_back(int(lo));
      (m == &source ? ls : lt).push_back(int(hi));
    }
  const LiverCorrespondence c = correspondLivers(source, ls, target, lt);
  std::vector<std::vector<Vec3>> curves(5);
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < 100; ++i) {
      const double t = M_PI * i / 99.0, phi = 2 * M_PI * k / 5;
      curves[k].push_back({85 * std::sin(t) * std::cos(phi), 58 * std::sin(t) * std::sin(phi), 44 * std::cos(t)});
    }
  for (auto _ : state)
    for (const auto& curve : curves) benchmark::DoNotOptimize(projectTargetCurve(c, curve));
}

void BM_SksurgeryPatientPlan(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::path(HEPATICA_SHARED_DATA_DIR) / "sksurgery-liver/patient_liver_models";
  if (!std::filesystem::exists(dir / "liver.vtk")) {
    state.SkipWithError("sksurgery patient not found (../shared/data)");
    return;
  }
  vtkSmartPointer<vtkPolyData> liver = io::readModel((dir / "liver.vtk").string())->polyData();
  vtkSmartPointer<vtkPolyData> pv = io::readModel((dir / "portal_vein.vtk").string())->polyData();
  vtkSmartPointer<vtkPolyData> hv = io::readModel((dir / "hepatic_veins.vtk").string())->polyData();
  std::array<double, 6> b;
  liver->GetBounds(b.data());
  HepatectomyInputs in;
  in.liver = gridCovering(b, 1.0, 10.0);
  PlacedMask p = in.liver, h = in.liver;
  voxeliseSurface(liver, in.liver);
  voxeliseSurface(pv, p);
  voxeliseSurface(hv, h);
  in.portal = p.mask;
  in.hepatic = h.mask;
  in.liverSurface = liver;
  for (auto _ : state) benchmark::DoNotOptimize(planHepatectomy(in));
}

} // namespace

BENCHMARK(BM_SegmentsPlanar512)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SegmentsTerritory512)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SkeletonsAndBranches512)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_WholePlan512)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SurfacePath12k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProjectFiveCurves12k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SksurgeryPatientPlan)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
