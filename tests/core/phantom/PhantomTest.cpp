// Tests of the synthetic abdominal CT phantom (the built-in demo case).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include <gtest/gtest.h>
#include <omp.h>
#include <vtkImageData.h>
#include <vtkOBJReader.h>
#include <vtkPNGWriter.h>
#include <vtkSmartPointer.h>

#include "phantom/AbdominalPhantom.h"
#include "phantom/PhantomAnatomy.h"
#include "phantom/PhantomRasterizer.h"

using namespace hepatica;
using phantom::Organ;

namespace {
void writeSlice(VolumeNode* vol, int axis, int index, const std::string& path, double level, double window) {
  vtkImageData* img = vol->imageData();
  int d[3];
  img->GetDimensions(d);
  const int u = 0, v = axis == 2 ? 1 : 2;
  const Vec3 sp = vol->geometry().spacing;
  const int h = int(std::lround(d[v] * sp[v] / sp[u])); // square pixels
  auto png = vtkSmartPointer<vtkImageData>::New();
  png->SetDimensions(d[u], h, 1);
  png->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* out = static_cast<unsigned char*>(png->GetScalarPointer());
  auto* in = static_cast<short*>(img->GetScalarPointer());
  for (int r = 0; r < h; ++r)
    for (int a = 0; a < d[u]; ++a) {
      int ijk[3];
      ijk[u] = a, ijk[axis] = index;
      ijk[v] = std::min(d[v] - 1, int(r * double(d[v]) / h));
      const double hu = in[(size_t(ijk[2]) * d[1] + ijk[1]) * d[0] + ijk[0]];
      const double t = std::clamp((hu - (level - window / 2)) / window, 0.0, 1.0);
      // PNG rows run bottom-up: axial shows anterior on top, coronal superior on top.
      out[size_t(axis == 2 ? h - 1 - r : r) * d[u] + a] = static_cast<unsigned char>(255 * t);
    }
  auto w = vtkSmartPointer<vtkPNGWriter>::New();
  w->SetFileName(path.c_str());
  w->SetInputData(png);
  w->Write();
}

/// Read access to a phantom's voxels by index.
struct Grid {
  int n[3];
  const int16_t* ct;
  const uint8_t* label;
  const uint8_t* organ;
  ImageGeometry g;
  explicit Grid(const Phantom& p) {
    p.ct->imageData()->GetDimensions(n);
    ct = static_cast<const int16_t*>(p.ct->imageData()->GetScalarPointer());
    label = static_cast<const uint8_t*>(p.liverLabel->layer(0)->GetScalarPointer());
    organ = p.organs ? static_cast<const uint8_t*>(p.organs->layer(0)->GetScalarPointer()) : nullptr;
    g = p.ct->geometry();
  }
  size_t size() const { return size_t(n[0]) * n[1] * n[2]; }
  size_t at(int i, int j, int k) const { return (size_t(k) * n[1] + j) * n[0] + i; }
  bool inside(int i, int j, int k) const { return i >= 0 && j >= 0 && k >= 0 && i < n[0] && j < n[1] && k < n[2]; }
  std::array<int, 3> index(const Vec3& lps) const {
    const Vec3 f = g.physicalToIndex(lps);
    return {int(std::lround(f[0])), int(std::lround(f[1])), int(std::lround(f[2]))};
  }
  /// Whether every voxel within r (in-plane) / rz (slices) of (i,j,k) satisfies pred.
  template <class F> bool neighbourhood(int i, int j, int k, int r, int rz, F pred) const {
    for (int c = -rz; c <= rz; ++c)
      for (int b = -r; b <= r; ++b)
        for (int a = -r; a <= r; ++a)
          if (!inside(i + a, j + b, k + c) || !pred(at(i + a, j + b, k + c))) return false;
    return true;
  }
};

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }
double variance(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / double(v.size() - 1);
}

PhantomOptions smallOptions(uint64_t seed) {
  PhantomOptions o;
  o.size = {160, 160, 40};
  o.spacing = {0.8, 0.8, 3.0};
  o.seed = seed;
  return o;
}

} // namespace

/// The shipped default case, generated once for the whole suite.
class DefaultPhantom : public ::testing::Test {
protected:
  static void SetUpTestSuite() { phantom_ = new Phantom(generatePhantom(PhantomOptions{})); }
  static void TearDownTestSuite() {
    delete phantom_;
    phantom_ = nullptr;
  }
  static const Phantom& ph() { return *phantom_; }
  static Phantom* phantom_;
};
Phantom* DefaultPhantom::phantom_ = nullptr;

TEST(Phantom, SameSeedGivesIdenticalVoxelsWhateverTheThreadCount) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Phantom a = generatePhantom(smallOptions(7));
  omp_set_num_threads(std::max(2, threads));
  const Phantom b = generatePhantom(smallOptions(7));
  omp_set_num_threads(threads);
  const Grid ga(a), gb(b);
  EXPECT_TRUE(std::equal(ga.ct, ga.ct + ga.size(), gb.ct));
  EXPECT_TRUE(std::equal(ga.label, ga.label + ga.size(), gb.label));
  EXPECT_TRUE(std::equal(ga.organ, ga.organ + ga.size(), gb.organ));
  ASSERT_EQ(a.seeds.size(), b.seeds.size());
  for (size_t i = 0; i < a.seeds.size(); ++i) EXPECT_EQ(a.seeds[i], b.seeds[i]);
}

TEST(Phantom, DifferentSeedsGiveDifferentPhantoms) {
  const Phantom a = generatePhantom(smallOptions(1)), b = generatePhantom(smallOptions(2));
  const Grid ga(a), gb(b);
  size_t ctDiff = 0, labelDiff = 0;
  for (size_t i = 0; i < ga.size(); ++i) ctDiff += ga.ct[i] != gb.ct[i], labelDiff += ga.label[i] != gb.label[i];
  EXPECT_GT(ctDiff, ga.size() / 2);   // noise differs everywhere
  EXPECT_GT(labelDiff, size_t(1000)); // and so does the liver's shape
}

TEST_F(DefaultPhantom, GeometryIsAsRequested) {
  const PhantomOptions o;
  int d[3];
  ph().ct->imageData()->GetDimensions(d);
  EXPECT_EQ(d[0], o.size[0]);
  EXPECT_EQ(d[1], o.size[1]);
  EXPECT_EQ(d[2], o.size[2]);
  EXPECT_EQ(ph().ct->imageData()->GetScalarType(), VTK_SHORT);
  const ImageGeometry& g = ph().ct->geometry();
  const Vec3 c = phantomGridCentre();
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(g.spacing[a], o.spacing[a]);
    EXPECT_NEAR(g.origin[a], c[a] - 0.5 * (o.size[a] - 1) * o.spacing[a], 1e-9);
    double s[3];
    ph().ct->imageData()->GetSpacing(s);
    EXPECT_EQ(s[a], 1.0); // voxel indices in the image, placement in the geometry
  }
  EXPECT_TRUE(ph().liverLabel->geometry().approxEquals(g));
  int ld[3];
  ph().liverLabel->dimensions(ld);
  EXPECT_TRUE(std::equal(ld, ld + 3, d));
  ASSERT_NE(ph().liverLabel->segmentByName("Liver"), nullptr);
  EXPECT_EQ(ph().liverLabel->segmentByName("Liver")->labelValue, 1);
}

TEST_F(DefaultPhantom, LiverVolumeIsPlausibleAndMatchesTheLabel) {
  EXPECT_GT(ph().liverVolumeML, 1200);
  EXPECT_LT(ph().liverVolumeML, 1900);
  EXPECT_NEAR(ph().liverLabel->volumeML(ph().liverLabel->segmentByName("Liver")->id), ph().liverVolumeML, 1e-6);
  // The label is the liver shape minus the embedded IVC and gallbladder: a little smaller.
  EXPECT_LT(ph().liverVolumeML, ph().liverShapeVolumeML);
  EXPECT_GT(ph().liverVolumeML, 0.9 * ph().liverShapeVolumeML);
}

TEST_F(DefaultPhantom, ParenchymaHasTheRequestedMeanHU) {
  const Grid g(ph());
  const auto liverOnly = [&](size_t v) { return g.organ[v] == uint8_t(Organ::Liver); };
  std::vector<double> hu;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i)
        if (g.label[g.at(i, j, k)] && g.neighbourhood(i, j, k, 1, 1, liverOnly)) hu.push_back(g.ct[g.at(i, j, k)]);
  ASSERT_GT(hu.size(), size_t(100000));
  EXPECT_NEAR(mean(hu), PhantomOptions{}.liverHU, 4.0);
}

TEST_F(DefaultPhantom, NoiseHasTheRequestedSigmaAndIsCorrelated) {
  // Homogeneous parenchyma far from vessels and edges. The noise of adjacent
  // slices is independent, so sigma = std(I(k+1) - I(k)) / sqrt(2); the
  // smooth inhomogeneity cancels in the differences.
  const Grid g(ph());
  const auto liverOnly = [&](size_t v) { return g.organ[v] == uint8_t(Organ::Liver); };
  std::vector<double> dz, dx;
  for (int k = 0; k + 1 < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; j += 2)
      for (int i = 0; i + 1 < g.n[0]; i += 2)
        if (g.organ[g.at(i, j, k)] == uint8_t(Organ::Liver) && g.neighbourhood(i, j, k, 3, 1, liverOnly)) {
          dz.push_back(double(g.ct[g.at(i, j, k + 1)]) - g.ct[g.at(i, j, k)]);
          dx.push_back(double(g.ct[g.at(i + 1, j, k)]) - g.ct[g.at(i, j, k)]);
        }
  ASSERT_GT(dz.size(), size_t(20000));
  const double sigma2 = variance(dz) / 2;
  EXPECT_NEAR(std::sqrt(sigma2), PhantomOptions{}.noiseSigma, 0.2 * PhantomOptions{}.noiseSigma);
  const double rho = 1 - variance(dx) / (2 * sigma2);
  EXPECT_GT(rho, 0.2);
  EXPECT_NEAR(rho, phantom::noiseNeighbourCorrelation(0.5, 0.75), 0.1);
}

TEST_F(DefaultPhantom, VenaCavaIsExcludedAndBrighterThanLiver) {
  const Grid g(ph());
  std::vector<double> ivc;
  size_t labelled = 0, nextToLiver = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 1; j + 1 < g.n[1]; ++j)
      for (int i = 1; i + 1 < g.n[0]; ++i) {
        const size_t v = g.at(i, j, k);
        if (g.organ[v] != uint8_t(Organ::VenaCava)) continue;
        labelled += g.label[v];
        ivc.push_back(g.ct[v]);
        nextToLiver += g.label[v - 1] || g.label[v + 1] || g.label[v - g.n[0]] || g.label[v + g.n[0]];
      }
  ASSERT_GT(ivc.size(), size_t(5000));
  EXPECT_EQ(labelled, size_t(0));
  EXPECT_GT(mean(ivc), PhantomOptions{}.liverHU + 40);
  EXPECT_GT(nextToLiver, size_t(500)); // partly embedded in the liver
}

TEST_F(DefaultPhantom, IntrahepaticVesselsAreInTheLabelAndBright) {
  const Grid g(ph());
  std::vector<double> hu;
  size_t inLabel = 0, tested = 0;
  for (const auto& s : ph().vessels) {
    if (!s.intrahepatic || std::min(s.ra, s.rb) < 2.0) continue;
    const auto ijk = g.index(phantom::mul(phantom::add(s.a, s.b), 0.5));
    if (!g.inside(ijk[0], ijk[1], ijk[2])) continue;
    const size_t v = g.at(ijk[0], ijk[1], ijk[2]);
    if (g.organ[v] == uint8_t(Organ::Tumour) || g.organ[v] == uint8_t(Organ::VenaCava)) continue;
    ++tested;
    inLabel += g.label[v];
    hu.push_back(g.ct[v]);
  }
  ASSERT_GT(tested, size_t(30));
  EXPECT_EQ(inLabel, tested);
  EXPECT_GT(mean(hu), PhantomOptions{}.liverHU + 50);
  // The extrahepatic portal trunk is drawn but not labelled.
  size_t portalOutside = 0, portalOutsideLabelled = 0;
  for (size_t v = 0; v < g.size(); ++v)
    if (g.organ[v] == uint8_t(Organ::PortalVein)) ++portalOutside, portalOutsideLabelled += g.label[v];
  EXPECT_GT(portalOutside, size_t(500));
  EXPECT_EQ(portalOutsideLabelled, size_t(0));
}

namespace {

/// Voxels of `organ` face-adjacent to the liver label (the label dilated by
/// one voxel overlaps them), and their mean HU.
std::pair<size_t, double> contactWithLiver(const Grid& g, Organ organ) {
  size_t n = 0;
  double sum = 0;
  const size_t sx = 1, sy = size_t(g.n[0]), sz = sy * g.n[1];
  for (int k = 1; k + 1 < g.n[2]; ++k)
    for (int j = 1; j + 1 < g.n[1]; ++j)
      for (int i = 1; i + 1 < g.n[0]; ++i) {
        const size_t v = g.at(i, j, k);
        if (g.organ[v] != uint8_t(organ)) continue;
        if (g.label[v - sx] || g.label[v + sx] || g.label[v - sy] || g.label[v + sy] || g.label[v - sz] ||
            g.label[v + sz])
          ++n, sum += g.ct[v];
      }
  return {n, n ? sum / double(n) : 0.0};
}

/// Seeds: one per lobe, every voxel within 10 mm labelled, parenchyma within 3 mm.
void expectSeedsDeepInBothLobes(const Phantom& p) {
  const Grid g(p);
  ASSERT_EQ(p.seeds.size(), 2u);
  EXPECT_LT(p.seeds[0][0], -40.0); // right lobe: patient's right
  EXPECT_GT(p.seeds[1][0], 0.0);   // left lobe: left of the midline
  for (const Vec3& s : p.seeds) {
    const auto c = g.index(s);
    ASSERT_TRUE(g.inside(c[0], c[1], c[2]));
    EXPECT_EQ(g.organ[g.at(c[0], c[1], c[2])], uint8_t(Organ::Liver));
    // Every voxel centre within 10 mm is labelled liver; within 3 mm is parenchyma.
    const Vec3& sp = g.g.spacing;
    const int r = int(std::ceil(10 / sp[0])), rz = int(std::ceil(10 / sp[2]));
    for (int c2 = -rz; c2 <= rz; ++c2)
      for (int b = -r; b <= r; ++b)
        for (int a = -r; a <= r; ++a) {
          const Vec3 q = g.g.indexToPhysical({double(c[0] + a), double(c[1] + b), double(c[2] + c2)});
          const double d = phantom::norm(phantom::sub(q, s));
          if (d > 10) continue;
          ASSERT_TRUE(g.inside(c[0] + a, c[1] + b, c[2] + c2));
          const size_t v = g.at(c[0] + a, c[1] + b, c[2] + c2);
          ASSERT_EQ(g.label[v], 1) << "label boundary within " << d << " mm of seed";
          if (d <= 3) EXPECT_EQ(g.organ[v], uint8_t(Organ::Liver));
        }
  }
}

/// Spleen and stomach touch the liver with CT numbers within 30 HU of it.
void expectNeighboursTouchTheLiver(const Phantom& p) {
  const Grid g(p);
  for (Organ o : {Organ::Spleen, Organ::Stomach}) {
    const auto [n, hu] = contactWithLiver(g, o);
    EXPECT_GT(n, size_t(200)) << phantom::organName(o) << " does not touch the liver";
    EXPECT_NEAR(hu, PhantomOptions{}.liverHU, 30.0) << phantom::organName(o);
  }
}

} // namespace

TEST_F(DefaultPhantom, SeedsLieDeepInParenchymaOfBothLobes) { expectSeedsDeepInBothLobes(ph()); }

TEST_F(DefaultPhantom, SpleenAndStomachTouchTheLiverWithSimilarIntensity) { expectNeighboursTouchTheLiver(ph()); }

class OtherSeeds : public ::testing::TestWithParam<uint64_t> {};

TEST_P(OtherSeeds, KeepTheHardPartsAndValidSeeds) {
  PhantomOptions o;
  o.seed = GetParam();
  o.tumourCount = 3;
  const Phantom p = generatePhantom(o);
  EXPECT_GT(p.liverVolumeML, 1200);
  EXPECT_LT(p.liverVolumeML, 1900);
  EXPECT_EQ(p.tumours.size(), 3u);
  expectSeedsDeepInBothLobes(p);
  expectNeighboursTouchTheLiver(p);
}

INSTANTIATE_TEST_SUITE_P(Phantom, OtherSeeds, ::testing::Values(2, 7));

TEST_F(DefaultPhantom, TumoursAreDarkAndInsideTheLabel) {
  const Grid g(ph());
  ASSERT_EQ(ph().tumours.size(), size_t(PhantomOptions{}.tumourCount));
  for (const auto& t : ph().tumours) {
    const auto c = g.index(t.centre);
    ASSERT_TRUE(g.inside(c[0], c[1], c[2]));
    EXPECT_EQ(g.label[g.at(c[0], c[1], c[2])], 1);
  }
  std::vector<double> hu;
  size_t outside = 0;
  for (size_t v = 0; v < g.size(); ++v)
    if (g.organ[v] == uint8_t(Organ::Tumour)) hu.push_back(g.ct[v]), outside += !g.label[v];
  ASSERT_GT(hu.size(), size_t(500));
  EXPECT_EQ(outside, size_t(0));
  EXPECT_LT(mean(hu), PhantomOptions{}.liverHU - 30);
}

TEST_F(DefaultPhantom, BodyHasAirFatBoneAndLungs) {
  const Grid g(ph());
  EXPECT_LE(g.ct[g.at(2, 2, g.n[2] / 2)], -900); // air in the corner
  std::array<std::vector<double>, int(Organ::Count)> hu;
  for (size_t v = 0; v < g.size(); v += 7) hu[g.organ[v]].push_back(g.ct[v]);
  EXPECT_NEAR(mean(hu[int(Organ::Fat)]), -100, 15);
  EXPECT_NEAR(mean(hu[int(Organ::Lung)]), -850, 40);
  EXPECT_GT(mean(hu[int(Organ::Bone)]), 200);
  EXPECT_NEAR(mean(hu[int(Organ::Muscle)]), 50, 15);
  EXPECT_NEAR(mean(hu[int(Organ::Spleen)]), 108, 10);
  EXPECT_GT(hu[int(Organ::Heart)].size(), size_t(1000));
  EXPECT_GT(hu[int(Organ::Kidney)].size(), size_t(1000));
}

TEST(Phantom, InvalidOptionsThrowWithAClearMessage) {
  auto expectThrow = [](PhantomOptions o, const std::string& fragment) {
    try {
      generatePhantom(o);
      ADD_FAILURE() << "no exception for " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  PhantomOptions o;
  o.size = {0, 384, 120};
  expectThrow(o, "size x");
  o = {}, o.size = {384, 384, 4};
  expectThrow(o, "size z");
  o = {}, o.size = {1024, 1024, 1024};
  expectThrow(o, "at most");
  o = {}, o.spacing = {0.3, 0.75, 2};
  expectThrow(o, "in-plane spacing x");
  o = {}, o.spacing = {0.75, 0.75, 5};
  expectThrow(o, "slice spacing");
  o = {}, o.noiseSigma = 50;
  expectThrow(o, "noise sigma");
  o = {}, o.noiseSigma = -1;
  expectThrow(o, "noise sigma");
  o = {}, o.tumourCount = 9;
  expectThrow(o, "tumour count");
  o = {}, o.liverHU = 1000;
  expectThrow(o, "liver HU");
}

TEST(Phantom, CancellationStopsGeneration) {
  Progress p([](double, const std::string&) {});
  p.cancel();
  EXPECT_THROW(generatePhantom(smallOptions(1), p), Cancelled);
  int reports = 0;
  Progress counting([&](double, const std::string&) { ++reports; });
  generatePhantom(smallOptions(1), counting);
  EXPECT_GT(reports, 5); // per slab of slices
}

TEST(Phantom, NoiseFreeOptionGivesExactCTNumbers) {
  PhantomOptions o = smallOptions(3);
  o.noiseSigma = 0;
  o.liverInhomogeneityHU = 0;
  const Phantom p = generatePhantom(o);
  const Grid g(p);
  const auto liverOnly = [&](size_t v) { return g.organ[v] == uint8_t(Organ::Liver); };
  size_t n = 0, exact = 0;
  for (int k = 1; k + 1 < g.n[2]; ++k)
    for (int j = 2; j + 2 < g.n[1]; ++j)
      for (int i = 2; i + 2 < g.n[0]; ++i)
        if (g.neighbourhood(i, j, k, 2, 1, liverOnly)) ++n, exact += g.ct[g.at(i, j, k)] == int(o.liverHU);
  ASSERT_GT(n, size_t(10000));
  // Away from edges the CT number is exact (a few voxels hold a sliver of a
  // vessel too small to flip their organ id).
  EXPECT_GT(double(exact), 0.999 * double(n));
}

TEST(PhantomPreview, WritesPNGs) {
  const char* dir = std::getenv("HEPATICA_PHANTOM_PNG");
  if (!dir) GTEST_SKIP() << "set HEPATICA_PHANTOM_PNG=<dir> to write preview slices";
  PhantomOptions o;
  if (const char* mesh = std::getenv("HEPATICA_PHANTOM_MESH")) { // optional: a liver OBJ
    auto reader = vtkSmartPointer<vtkOBJReader>::New();
    reader->SetFileName(mesh);
    reader->Update();
    o.liverMesh = reader->GetOutput();
  }
  auto ph = generatePhantom(o);
  vtkImageData* img = ph.ct->imageData();
  int d[3];
  img->GetDimensions(d);
  for (double z : {-90.0, -60.0, -30.0, 0.0, 15.0, 30.0, 40.0, 60.0}) {
    const int k = int(std::lround(ph.ct->geometry().physicalToIndex({0, 0, z})[2]));
    writeSlice(ph.ct, 2, k, std::string(dir) + "/axial_" + std::to_string(int(z)) + ".png", 40, 400);
  }
  const int jc = int(std::lround(ph.ct->geometry().physicalToIndex({0, 0, 0})[1]));
  writeSlice(ph.ct, 1, jc, std::string(dir) + "/coronal.png", 40, 400);
  std::printf("liver %.0f ml (shape %.0f), supersampled %zu, seeds %zu clearance %.1f\n", ph.liverVolumeML,
              ph.liverShapeVolumeML, ph.supersampledVoxels, ph.seeds.size(), ph.seedClearanceMM);
  for (auto& s : ph.seeds) std::printf("seed %.1f %.1f %.1f\n", s[0], s[1], s[2]);
}
