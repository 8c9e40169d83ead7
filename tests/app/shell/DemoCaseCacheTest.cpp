// The GUI tests' demo case cache (tests/app/DemoCaseCache.h): what it serves
// is what the generator makes; other options or another library build are another case.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <vector>

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "TestData.h"
#include "app/DemoCaseCache.h"

using namespace hepatica;

namespace {

PhantomOptions smallCase() {
  PhantomOptions o;
  o.size = {96, 96, 40};
  o.spacing = {0.8, 0.8, 3.0};
  return o;
}

bool sameVoxels(vtkImageData* a, vtkImageData* b) {
  if (!a || !b || a->GetScalarType() != b->GetScalarType()) return false;
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  if (!std::equal(da, da + 3, db)) return false;
  const size_t bytes = size_t(a->GetNumberOfPoints()) * size_t(a->GetScalarSize());
  return std::memcmp(a->GetScalarPointer(), b->GetScalarPointer(), bytes) == 0;
}

} // namespace

TEST(DemoCaseCache, ServesTheGeneratedCaseVoxelForVoxel) {
  const auto root = test::tempDir("demo-case-cache");
  bool cached = true;
  const Phantom fresh = test::cachedDemoPhantom(smallCase(), root, noProgress(), &cached);
  EXPECT_FALSE(cached);
  const Phantom again = test::cachedDemoPhantom(smallCase(), root, noProgress(), &cached);
  ASSERT_TRUE(cached);
  EXPECT_TRUE(sameVoxels(fresh.ct->imageData(), again.ct->imageData()));
  EXPECT_TRUE(again.ct->geometry().approxEquals(fresh.ct->geometry(), 1e-9));
  EXPECT_EQ(again.ct->name(), fresh.ct->name());
  EXPECT_TRUE(sameVoxels(fresh.liverLabel->layer(0), again.liverLabel->layer(0)));
  ASSERT_EQ(again.liverLabel->segments().size(), 1u);
  EXPECT_EQ(again.liverLabel->segments()[0].name, fresh.liverLabel->segments()[0].name);
  EXPECT_EQ(again.liverLabel->segments()[0].labelValue, fresh.liverLabel->segments()[0].labelValue);
  ASSERT_EQ(again.seeds.size(), fresh.seeds.size());
  for (size_t i = 0; i < fresh.seeds.size(); ++i)
    for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(again.seeds[i][a], fresh.seeds[i][a]);

  // The case of an older build of the library: replaced, not read.
  for (const auto& entry : std::filesystem::directory_iterator(root)) std::ofstream(entry.path() / "key.txt") << "older";
  test::cachedDemoPhantom(smallCase(), root, noProgress(), &cached);
  EXPECT_FALSE(cached);
  test::cachedDemoPhantom(smallCase(), root, noProgress(), &cached);
  EXPECT_TRUE(cached);
  size_t folders = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(root)) ++folders;
  EXPECT_EQ(folders, 1u) << "one case, no partial folders left";
}

TEST(DemoCaseCache, EveryOptionNamesAnotherCase) {
  const std::string base = test::demoCaseName(smallCase());
  ASSERT_FALSE(base.empty());
  const std::vector<std::function<void(PhantomOptions&)>> changes = {
      [](PhantomOptions& o) { o.size[2] = 41; },         [](PhantomOptions& o) { o.spacing[0] = 0.7; },
      [](PhantomOptions& o) { o.seed = 2; },             [](PhantomOptions& o) { o.noiseSigma = 10; },
      [](PhantomOptions& o) { o.noiseCorrelationMM = 1; }, [](PhantomOptions& o) { o.liverHU = 90; },
      [](PhantomOptions& o) { o.liverInhomogeneityHU = 0; }, [](PhantomOptions& o) { o.tumourHU = 60; },
      [](PhantomOptions& o) { o.tumourCount = 1; },      [](PhantomOptions& o) { o.organMap = false; }};
  for (size_t i = 0; i < changes.size(); ++i) {
    PhantomOptions o = smallCase();
    changes[i](o);
    EXPECT_NE(test::demoCaseName(o), base) << "change " << i;
  }
  PhantomOptions withMesh = smallCase();
  withMesh.liverMesh = vtkSmartPointer<vtkPolyData>::New();
  EXPECT_TRUE(test::demoCaseKey(withMesh).empty()) << "a liver mesh is not cached";
  EXPECT_EQ(test::demoCaseKey(smallCase()).rfind(base, 0), 0u) << "the key is the name plus the library build";
}
