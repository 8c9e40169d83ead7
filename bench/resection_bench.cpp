// Hepatectomy planning speed (docs/resection.md): functional segments and
// volumes on a 512 x 512 x 200 label (0.7 x 0.7 x 1.0 mm, the synthetic
// liver of the tests), vessel skeletons and branch naming, the whole plan,
// surface shortest paths on a 12k-vertex sphere, and the whole plan on the
// sksurgery patient (skipped where ../shared/data is absent); projection of
// curves (direct, in one batch, through a reference liver) and of segments. Run:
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
#include "resection/projection/SegmentProjection.h"
#include "scene/SegmentationNode.h"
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

/// Two 12k-vertex livers and a third as the reference, with the axis-extreme landmarks.
struct ThreeLivers {
  MappedLiver source, target, reference;
  std::vector<int> ls, lt, lr;
  std::vector<std::vector<Vec3>> curves; // five 100-point curves on the target
};

const ThreeLivers& threeLivers() {
  static const ThreeLivers t = [] {
    ThreeLivers l;
    const TriMesh source = test::ellipsoid(35, 80, 60, 45), target = test::ellipsoid(34, 85, 58, 44),
                  reference = test::ellipsoid(33, 82, 62, 46);
    auto extremes = [](const TriMesh& m) {
      std::vector<int> lm;
      for (int a = 0; a < 3; ++a) {
        Eigen::Index lo, hi;
        m.V.col(a).minCoeff(&lo);
        m.V.col(a).maxCoeff(&hi);
        lm.push_back(int(lo)), lm.push_back(int(hi));
      }
      return lm;
    };
    l.source = mapLiver(source), l.target = mapLiver(target), l.reference = mapLiver(reference);
    l.ls = extremes(source), l.lt = extremes(target), l.lr = extremes(reference);
    l.curves.resize(5);
    for (int k = 0; k < 5; ++k)
      for (int i = 0; i < 100; ++i) {
        const double th = M_PI * i / 99.0, phi = 2 * M_PI * k / 5;
        l.curves[k].push_back({85 * std::sin(th) * std::cos(phi), 58 * std::sin(th) * std::sin(phi), 44 * std::cos(th)});
      }
    return l;
  }();
  return t;
}

/// Five 100-point curves projected one by one between two 12k-vertex livers once their correspondence exists.
void BM_ProjectFiveCurves12k(benchmark::State& state) {
  const ThreeLivers& l = threeLivers();
  const LiverCorrespondence c = directRoute(l.source, l.ls, l.target, l.lt).legs.front();
  for (auto _ : state)
    for (const auto& curve : l.curves) benchmark::DoNotOptimize(projectTargetCurve(c, curve));
}

/// The five curves in one batch (one set of locators per leg), direct.
void BM_ProjectFiveCurvesBatch12k(benchmark::State& state) {
  const ThreeLivers& l = threeLivers();
  const ProjectionRoute route = directRoute(l.source, l.ls, l.target, l.lt);
  for (auto _ : state) benchmark::DoNotOptimize(projectTargetCurves(route, l.curves));
}

/// The same through the reference liver (two legs).
void BM_ProjectFiveCurvesThroughReference12k(benchmark::State& state) {
  const ThreeLivers& l = threeLivers();
  const ProjectionRoute route = referenceRoute(l.source, l.ls, l.reference, l.lr, l.target, l.lt);
  for (auto _ : state) benchmark::DoNotOptimize(projectTargetCurves(route, l.curves));
}

/// Building the route itself (the FLASH alignments; conformal maps already made): direct vs through the reference.
void BM_AlignDirect12k(benchmark::State& state) {
  const ThreeLivers& l = threeLivers();
  for (auto _ : state) benchmark::DoNotOptimize(directRoute(l.source, l.ls, l.target, l.lt));
}
void BM_AlignThroughReference12k(benchmark::State& state) {
  const ThreeLivers& l = threeLivers();
  for (auto _ : state) benchmark::DoNotOptimize(referenceRoute(l.source, l.ls, l.reference, l.lr, l.target, l.lt));
}

/// Four segments of the target carried onto the source's 1 mm label (harmonic extension on the 2 mm grid).
void BM_ProjectSegments1mm(benchmark::State& state) {
  const ThreeLivers& l = threeLivers();
  const ProjectionRoute route = directRoute(l.source, l.ls, l.target, l.lt);
  auto voxelised = [](const TriMesh& m, double spacing) {
    const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
    PlacedMask g = gridCovering({lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]}, spacing, 3.0);
    voxeliseSurface(toPolyData(m), g);
    return g;
  };
  const PlacedMask liver = voxelised(l.source.mesh, 1.0);
  PlacedMask t = voxelised(l.target.mesh, 1.0);
  for (int z = 0; z < t.mask.nz; ++z)
    for (int y = 0; y < t.mask.ny; ++y)
      for (int x = 0; x < t.mask.nx; ++x)
        if (t.mask.at(x, y, z)) {
          const Vec3 p = t.position(x, y, z);
          t.mask.at(x, y, z) = uint8_t(1 + (p[0] > 15.3) + 2 * (p[2] > -5.5));
        }
  std::vector<Segment> segs(4);
  for (int k = 0; k < 4; ++k) segs[size_t(k)].id = segs[size_t(k)].name = "Q" + std::to_string(k + 1), segs[size_t(k)].labelValue = k + 1;
  auto node = vtkSmartPointer<SegmentationNode>::Take(SegmentationNode::New());
  node->setContent({imageFromMask(t.mask)}, segs, t.geometry);
  for (auto _ : state) benchmark::DoNotOptimize(projectSegments(route, *node, liver));
  state.counters["liver_voxels"] = double(countNonZero(liver.mask));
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
BENCHMARK(BM_ProjectFiveCurvesBatch12k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProjectFiveCurvesThroughReference12k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AlignDirect12k)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_AlignThroughReference12k)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ProjectSegments1mm)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SksurgeryPatientPlan)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
