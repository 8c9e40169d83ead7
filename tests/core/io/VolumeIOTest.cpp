// Volume round trips in every format and type, and the shared CT data.
#include <filesystem>

#include <gtest/gtest.h>

#include "IoTestUtil.h"
#include "TestData.h"
#include "io/VolumeIO.h"
#include "scene/VolumeNode.h"

namespace fs = std::filesystem;
using namespace hepatica;
using namespace hepatica::test;

namespace {

struct Case {
  std::string ext;
  double tol;  // NIfTI-1 stores geometry as float32
};

class VolumeRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(VolumeRoundTrip, KeepsTypeGeometryAndVoxels) {
  const auto dir = tempDir("volrt");
  for (int type : {VTK_SHORT, VTK_FLOAT, VTK_DOUBLE, VTK_UNSIGNED_CHAR, VTK_INT, VTK_UNSIGNED_SHORT}) {
    auto v = patternVolume(type);
    const std::string path = (dir / ("v" + std::to_string(type) + GetParam().ext)).string();
    io::writeVolume(*v, path);
    auto r = io::readVolume(path);
    EXPECT_TRUE(sameVoxels(v->imageData(), r->imageData())) << path;
    EXPECT_TRUE(r->geometry().approxEquals(v->geometry(), GetParam().tol)) << path;
  }
  // No temporary files are left behind.
  for (auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().rfind(".hepatica-tmp", 0), std::string::npos);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Formats, VolumeRoundTrip,
                         ::testing::Values(Case{".nrrd", 1e-12}, Case{".nhdr", 1e-12}, Case{".mha", 1e-12},
                                           Case{".mhd", 1e-12}, Case{".nii", 1e-5}, Case{".nii.gz", 1e-5}),
                         [](const auto& info) {
                           std::string s = info.param.ext.substr(1);
                           std::replace(s.begin(), s.end(), '.', '_');
                           return s;
                         });

TEST(VolumeIO, FlippedAxesRoundTrip) {
  const auto dir = tempDir("volflip");
  ImageGeometry g;
  g.direction = {{{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}}};  // determinant -1
  g.spacing = {0.5, 0.75, 3};
  g.origin = {10, -20, 30};
  for (const char* ext : {".nrrd", ".nii.gz", ".mha"}) {
    auto v = patternVolume(VTK_SHORT, g);
    const std::string path = (dir / (std::string("f") + ext)).string();
    io::writeVolume(*v, path);
    EXPECT_TRUE(io::readVolume(path)->geometry().approxEquals(g, 1e-5)) << ext;
  }
  fs::remove_all(dir);
}

TEST(VolumeIO, DetachedHeaderWritesDataBeside) {
  const auto dir = tempDir("voldetached");
  auto v = patternVolume(VTK_SHORT);
  io::writeVolume(*v, (dir / "a.nhdr").string());
  io::writeVolume(*v, (dir / "b.mhd").string());
  size_t files = 0;
  for (auto& e : fs::directory_iterator(dir)) ++files, (void)e;
  EXPECT_EQ(files, 4u);  // two headers, two data files
  fs::remove_all(dir);
}

TEST(VolumeIO, ProtectedInputIsNotOverwritten) {
  const auto dir = tempDir("volprot");
  const std::string path = (dir / "in.nrrd").string();
  auto v = patternVolume(VTK_SHORT);
  io::writeVolume(*v, path);
  const std::string before = readFile(path);
  io::WriteOptions o;
  o.protectedInputs = {path};
  expectIOError([&] { io::writeVolume(*v, path, o); }, path, "refusing to overwrite");
  EXPECT_EQ(readFile(path), before);
  fs::remove_all(dir);
}

TEST(VolumeIO, DetectFileKind) {
  EXPECT_EQ(io::detectFileKind("/x/ct.nii.gz"), io::FileKind::Volume);
  EXPECT_EQ(io::detectFileKind("/x/a.seg.nrrd"), io::FileKind::Segmentation);
  EXPECT_EQ(io::detectFileKind("/x/a.vtp"), io::FileKind::Model);
  EXPECT_EQ(io::detectFileKind("/x/a.mrk.json"), io::FileKind::Markups);
  EXPECT_EQ(io::detectFileKind("/x/a.hepatica"), io::FileKind::SceneBundle);
  EXPECT_EQ(io::detectFileKind("/x/a.docx"), io::FileKind::Unknown);
  const auto dir = tempDir("kind");
  EXPECT_EQ(io::detectFileKind(dir.string()), io::FileKind::DicomDirectory);
  writeFile((dir / "scene.json").string(), "{}");
  EXPECT_EQ(io::detectFileKind(dir.string()), io::FileKind::SceneBundle);
  writeFile((dir / "s.nrrd").string(), "NRRD0004\ntype: uchar\nSegment0_ID:=x\n\n");
  EXPECT_EQ(io::detectFileKind((dir / "s.nrrd").string()), io::FileKind::Segmentation);
  fs::remove_all(dir);
}

TEST(VolumeIOShared, NiftiCt) {
  HEPATICA_REQUIRE_SHARED(path, "totalseg-ct/example_ct.nii.gz");
  auto v = io::readVolume(path.string());
  int d[3];
  v->imageData()->GetDimensions(d);
  EXPECT_EQ(d[0], 122);
  EXPECT_EQ(d[1], 101);
  EXPECT_EQ(d[2], 112);
  EXPECT_EQ(v->imageData()->GetScalarType(), VTK_INT);
  EXPECT_NEAR(v->geometry().spacing[0], 3.0, 1e-4);
  double range[2];
  v->imageData()->GetScalarRange(range);
  EXPECT_EQ(range[0], -1207);
  EXPECT_EQ(range[1], 3382);
}

TEST(VolumeIOShared, DicomSeriesJpeg2000MatchesNiftiGrid) {
  HEPATICA_REQUIRE_SHARED(dir, "totalseg-ct/example_ct_dicom");
  HEPATICA_REQUIRE_SHARED(ref, "totalseg-ct/example_seg_dicom.nii.gz");
  auto series = io::listDicomSeries(dir.string());
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].sliceCount, 20);
  auto v = io::readVolume(dir.string());
  EXPECT_EQ(v->imageData()->GetScalarType(), VTK_SHORT);
  int d[3];
  v->imageData()->GetDimensions(d);
  EXPECT_EQ(d[0], 512);
  EXPECT_EQ(d[1], 512);
  EXPECT_EQ(d[2], 20);
  EXPECT_NEAR(v->geometry().spacing[2], 2.0, 1e-3);
  double range[2];
  v->imageData()->GetScalarRange(range);
  EXPECT_LE(range[0], -1000);  // air in HU: rescale intercept applied
  EXPECT_GT(range[1], 500);    // bone
  // The label map TotalSegmentator made from this series (via dcm2niix) has
  // the same grid with the row axis reversed; its NIfTI geometry is float32,
  // hence the tolerance.
  auto labels = io::readVolume(ref.string());
  int e[3];
  labels->imageData()->GetDimensions(e);
  EXPECT_TRUE(std::equal(d, d + 3, e));
  ImageGeometry flipped = v->geometry();
  flipped.origin = v->geometry().indexToPhysical({0, double(d[1] - 1), 0});
  for (int r = 0; r < 3; ++r) flipped.direction[r][1] = -flipped.direction[r][1];
  EXPECT_TRUE(flipped.approxEquals(labels->geometry(), 1e-3));
  const auto b1 = v->physicalBounds(), b2 = labels->physicalBounds();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b1[i], b2[i], 1e-3);
  // Selecting the series explicitly gives the same volume.
  io::VolumeReadOptions o;
  o.seriesUID = series[0].uid;
  EXPECT_TRUE(sameVoxels(io::readVolume(dir.string(), o)->imageData(), v->imageData()));
}

} // namespace
