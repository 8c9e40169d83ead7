#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "SegTestUtil.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"

using namespace hepatica;
using namespace segtest;

namespace {
// A small abdomen: air, a body (fat/muscle), a liver ellipsoid (100 HU) with
// a vessel (180 HU) inside, a kidney-like organ (150 HU) touching it.
struct MiniAbdomen {
  Volume<float> ct;
  Mask liver;
  ImageGeometry geometry;
  std::vector<Vec3> seeds;
  MiniAbdomen() {
    const int nx = 96, ny = 96, nz = 40;
    geometry.spacing = {1.0, 1.0, 2.0};
    geometry.origin = {-48, -48, 0};
    ct = Volume<float>(nx, ny, nz, {1.0, 1.0, 2.0}, -1000.f);
    liver = Mask(nx, ny, nz, ct.spacing, 0);
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const double bx = (x - 48) / 45.0, by = (y - 48) / 40.0;
          if (bx * bx + by * by > 1) continue;
          float v = 40.f;  // muscle-ish
          const double lx = (x - 40) / 30.0, ly = (y - 45) / 24.0, lz = (z - 20) / 16.0;
          const bool inLiver = lx * lx + ly * ly + lz * lz <= 1;
          const double kx = (x - 74) / 10.0, ky = (y - 50) / 10.0, kz = (z - 20) / 8.0;
          if (kx * kx + ky * ky + kz * kz <= 1) v = 150.f;
          if (inLiver) v = 100.f;
          const bool vessel = (x - 40) * (x - 40) + (y - 45) * (y - 45) <= 9;
          if (inLiver && vessel) v = 180.f;
          ct.at(x, y, z) = v;
          liver.at(x, y, z) = inLiver;
        }
    addNoise(ct, 10.0);
    seeds = {geometry.indexToPhysical({30, 40, 20}), geometry.indexToPhysical({50, 52, 24})};
  }
};

LiverSegmentationParameters fastParams() {
  auto p = LiverSegmentationParameters::best();
  p.computeSurface = false;
  return p;
}
} // namespace

TEST(Pipeline, SegmentsTheMiniAbdomen) {
  MiniAbdomen a;
  for (auto mode : {GraphCutMode::Slice2D, GraphCutMode::Volume3D}) {
    auto p = fastParams();
    p.graphCut.mode = mode;
    p.graphCut.neighbourhood = mode == GraphCutMode::Slice2D ? 8 : 6;
    p.keepIntermediateMaps = true;
    auto r = segmentLiver(a.ct, a.geometry, a.seeds, p);
    ASSERT_TRUE(r.mask.sameGrid(a.ct));
    EXPECT_LT(voe(r.mask, a.liver), 10.0) << int(mode);
    EXPECT_EQ(r.mask.at(40, 45, 20), 1) << "vessel inside the liver belongs to it";
    EXPECT_EQ(r.mask.at(78, 50, 20), 0) << "kidney excluded";
    EXPECT_FALSE(r.voi.empty());
    EXPECT_EQ(r.mrl.nx, r.voi.size(0));
    EXPECT_GT(r.noiseSigma, 5.0);
    EXPECT_GE(r.timings.size(), 6u);
  }
}

TEST(Pipeline, SurfaceAndSegmentationNode) {
  MiniAbdomen a;
  auto p = LiverSegmentationParameters::best();
  auto r = segmentLiver(a.ct, a.geometry, a.seeds, p);
  ASSERT_TRUE(r.surface);
  EXPECT_GT(r.surface->GetNumberOfPoints(), 100);
  double b[6];
  r.surface->GetBounds(b);
  EXPECT_NEAR(b[0], -38.0, 3.0);  // placed in LPS mm around the liver (x 10..70 voxels)
  EXPECT_NEAR(b[1], 22.0, 3.0);
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(a.ct.nx, a.ct.ny, a.ct.nz);
  img->AllocateScalars(VTK_SHORT, 1);
  auto* s = static_cast<short*>(img->GetScalarPointer());
  for (size_t i = 0; i < a.ct.size(); ++i) s[i] = short(std::lround(a.ct.data[i]));
  auto node = vtkSmartPointer<VolumeNode>::New();
  node->setImageData(img, a.geometry);
  auto r2 = segmentLiver(*node, a.seeds, p);
  auto seg = liverSegmentationNode(*node, r2.mask);
  ASSERT_EQ(seg->segments().size(), 1u);
  EXPECT_EQ(seg->voxelCount(seg->segments()[0].id), countNonZero(r2.mask));
}

TEST(Pipeline, DeterministicAcrossThreadCounts) {
  MiniAbdomen a;
  auto p = fastParams();
  p.threads = 1;
  auto r1 = segmentLiver(a.ct, a.geometry, a.seeds, p);
  p.threads = 3;
  auto r3 = segmentLiver(a.ct, a.geometry, a.seeds, p);
  EXPECT_EQ(r1.mask.data, r3.mask.data);
}

TEST(Pipeline, BadInput) {
  MiniAbdomen a;
  auto p = fastParams();
  auto expectError = [&](const Volume<float>& ct, const std::vector<Vec3>& seeds, const std::string& what) {
    try {
      segmentLiver(ct, a.geometry, seeds, p);
      ADD_FAILURE() << "no error for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectError(a.ct, {}, "no seeds");
  expectError(a.ct, {{500, 0, 0}}, "outside the volume");
  expectError(a.ct, {a.geometry.indexToPhysical({2, 2, 5})}, "plausible liver range");  // air
  Volume<float> mr = a.ct;
  for (auto& v : mr.data) v = std::fabs(v);
  expectError(mr, a.seeds, "does not look like a CT");
}

TEST(Pipeline, CancellationThrows) {
  MiniAbdomen a;
  Progress progress([&](double f, const std::string&) {});
  progress.cancel();
  EXPECT_THROW(segmentLiver(a.ct, a.geometry, a.seeds, fastParams(), progress), Cancelled);
}

TEST(Pipeline, ParametersJsonRoundTrip) {
  auto p = LiverSegmentationParameters::paper();
  p.graphCut.mode = GraphCutMode::Volume3D;
  p.graphCut.neighbourhood = 26;
  p.postProcessing.bottleneckRatio = 0.55;
  p.mrl.iterations = 7;
  nlohmann::json j = p;
  auto q = j.get<LiverSegmentationParameters>();
  EXPECT_EQ(nlohmann::json(q), j);
  EXPECT_EQ(q.graphCut.mode, GraphCutMode::Volume3D);
  EXPECT_EQ(q.mrl.iterations, 7);
  // Partial files keep defaults; typos are reported.
  auto partial = nlohmann::json::parse(R"({"graphCut": {"alpha": 0.5}})").get<LiverSegmentationParameters>();
  EXPECT_EQ(partial.graphCut.alpha, 0.5);
  EXPECT_EQ(partial.seedModel.window, 9);
  EXPECT_THROW(nlohmann::json::parse(R"({"graphcut": {}})").get<LiverSegmentationParameters>(), std::invalid_argument);
  EXPECT_THROW(nlohmann::json::parse(R"({"mrl": {"iteration": 3}})").get<LiverSegmentationParameters>(),
               std::invalid_argument);
  EXPECT_THROW(nlohmann::json::parse(R"({"graphCut": {"mode": "4d"}})").get<LiverSegmentationParameters>(),
               std::invalid_argument);
}

TEST(Pipeline, PaperPresetHasThePapersValues) {
  auto p = LiverSegmentationParameters::paper();
  EXPECT_EQ(p.seedModel.window, 9);
  EXPECT_EQ(p.mrl.iterations, 5);
  EXPECT_EQ(p.anisotropy.kernelRadius, 3.0);
  EXPECT_EQ(p.anisotropy.lambda, 0.75);
  EXPECT_EQ(p.graphCut.alpha, 0.6);
  EXPECT_EQ(p.graphCut.mode, GraphCutMode::Slice2D);
  EXPECT_EQ(p.graphCut.neighbourhood, 8);
  EXPECT_EQ(p.postProcessing.bottleneckRatio, 0.6);
  EXPECT_EQ(p.postProcessing.outerAngleDeg, 135.0);
  EXPECT_EQ(p.postProcessing.minArcPixels, 60.0);
  EXPECT_FALSE(p.adaptiveModel.enabled);  // ours, fourth round
  EXPECT_EQ(p.seedModel.windowMM, 0.0);
  EXPECT_EQ(p.windowCompensation.gateSigmas, 0.0);
}

// The VOI search and the anisotropy report per slice, so Cancel stops them
// inside the stage: a cancel at the k-th report lets no further report out.
TEST(Pipeline, CancelStopsInsideTheVolumeOfInterestAndAnisotropy) {
  MiniAbdomen a;
  std::vector<std::string> messages;
  Progress all([&](double, const std::string& m) { messages.push_back(m); });
  segmentLiver(a.ct, a.geometry, a.seeds, fastParams(), all);
  auto first = [&](const std::string& m) {
    return size_t(std::find(messages.begin(), messages.end(), m) - messages.begin());
  };
  for (const auto& [stage, next] : {std::pair<std::string, std::string>{"volume of interest", "seed probability"},
                                    {"anisotropy", "graph cut"}}) {
    const size_t begin = first(stage), end = first(next);
    ASSERT_LT(begin, end) << stage;
    // At least one report per slice of the stride-2 map (VOI) or of the VOI (anisotropy).
    EXPECT_GE(end - begin - 1, size_t(a.ct.nz / 2)) << stage;
    const size_t cancelAt = begin + (end - begin) / 2;
    size_t reports = 0;
    Progress cancelled([&](double, const std::string&) {
      if (++reports == cancelAt + 1) cancelled.cancel();
    });
    EXPECT_THROW(segmentLiver(a.ct, a.geometry, a.seeds, fastParams(), cancelled), Cancelled) << stage;
    EXPECT_EQ(reports, cancelAt + 1) << stage;
  }
}
