// Segmentation round trips (.seg.nrrd with layers, plain labelmaps) and
// Slicer header compatibility.
#include <filesystem>

#include <gtest/gtest.h>
#include <vtkPointData.h>

#include "IoTestUtil.h"
#include "TestData.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/SegmentationNode.h"

namespace fs = std::filesystem;
using namespace hepatica;
using namespace hepatica::test;

namespace {

vtkSmartPointer<vtkImageData> box(const int dims[3], int x0, int x1) {
  auto m = vtkSmartPointer<vtkImageData>::New();
  m->SetDimensions(dims);
  m->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(m->GetScalarPointer());
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) *p++ = (x >= x0 && x <= x1 && y > 0 && z > 0);
  return m;
}

/// Liver and tumour overlap (two layers); a vessel is separate.
vtkSmartPointer<SegmentationNode> twoLayerSegmentation() {
  auto s = vtkSmartPointer<SegmentationNode>::New();
  s->setName("seg");
  const int dims[3] = {8, 6, 5};
  s->setGrid(dims, obliqueGeometry());
  const std::string liver = s->addSegment("Liver", {0.8, 0.4, 0.3});
  const std::string tumour = s->addSegment("Tumour", {0.9, 0.9, 0.1});
  const std::string vessel = s->addSegment("Vessel", {0.1, 0.2, 0.9});
  s->setSegmentMask(liver, box(dims, 0, 4));
  s->setSegmentMask(tumour, box(dims, 2, 3));
  s->setSegmentMask(vessel, box(dims, 6, 7));
  return s;
}

void expectSameSegmentation(const SegmentationNode& a, const SegmentationNode& b, double tol) {
  ASSERT_EQ(a.layerCount(), b.layerCount());
  ASSERT_EQ(a.segments().size(), b.segments().size());
  for (size_t i = 0; i < a.segments().size(); ++i) {
    const Segment &x = a.segments()[i], &y = b.segments()[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.color, y.color);
    EXPECT_EQ(x.labelValue, y.labelValue);
    EXPECT_EQ(x.layer, y.layer);
    EXPECT_EQ(x.tags, y.tags);
    EXPECT_EQ(a.voxelCount(x.id), b.voxelCount(y.id));
  }
  for (int l = 0; l < a.layerCount(); ++l) EXPECT_TRUE(sameVoxels(a.layer(l), b.layer(l)));
  EXPECT_TRUE(a.geometry().approxEquals(b.geometry(), tol));
}

TEST(SegmentationIO, SegNrrdTwoLayersRoundTrip) {
  auto s = twoLayerSegmentation();
  ASSERT_EQ(s->layerCount(), 2);
  const auto dir = tempDir("segrt");
  for (const char* name : {"a.seg.nrrd", "b.seg.nhdr"}) {
    const std::string path = (dir / name).string();
    io::writeSegmentation(*s, path);
    auto r = io::readSegmentation(path);
    expectSameSegmentation(*s, *r, 1e-12);
  }
  fs::remove_all(dir);
}

// The writer streams the voxels a slab (2^20 voxels) at a time: a grid of
// several slabs, one and two layers, gzip and raw, attached and detached data,
// with an uncompressed file's bytes checked against the layers directly.
TEST(SegmentationIO, SegNrrdStreamsGridsLargerThanOneSlab) {
  const int dims[3] = {160, 130, 120};  // 2.5 M voxels
  auto s = vtkSmartPointer<SegmentationNode>::New();
  s->setName("big");
  s->setGrid(dims, obliqueGeometry());
  const std::string liver = s->addSegment("Liver", {0.8, 0.4, 0.3});
  s->setSegmentMask(liver, box(dims, 10, 150));
  const auto dir = tempDir("segstream");
  for (int layers : {1, 2}) {
    if (layers == 2) s->setSegmentMask(s->addSegment("Tumour", {0.9, 0.9, 0.1}), box(dims, 40, 60));
    ASSERT_EQ(s->layerCount(), layers);
    for (bool compress : {true, false})
      for (const char* name : {"a.seg.nrrd", "b.seg.nhdr"}) {
        SCOPED_TRACE(std::string(name) + (compress ? " gzip " : " raw ") + std::to_string(layers));
        io::WriteOptions o;
        o.compress = compress;
        const std::string path = (dir / name).string();
        io::writeSegmentation(*s, path, o);
        expectSameSegmentation(*s, *io::readSegmentation(path), 1e-12);
        if (compress || std::string(name) != "a.seg.nrrd") continue;
        const std::string text = readFile(path);
        const size_t n = size_t(dims[0]) * dims[1] * dims[2];
        ASSERT_EQ(text.size() - (text.find("\n\n") + 2), n * layers);
        const char* voxels = text.data() + text.find("\n\n") + 2;
        for (size_t i = 0; i < n; i += 4099)
          for (int l = 0; l < layers; ++l)
            ASSERT_EQ(static_cast<unsigned char>(voxels[i * layers + l]),
                      static_cast<const unsigned char*>(s->layer(l)->GetScalarPointer())[i]) << "voxel " << i;
      }
  }
  fs::remove_all(dir);
}

TEST(SegmentationIO, SegNrrdHeaderHasSlicerKeys) {
  auto s = twoLayerSegmentation();
  const auto dir = tempDir("seghdr");
  const std::string path = (dir / "a.seg.nrrd").string();
  io::WriteOptions o;
  o.compress = false;
  io::writeSegmentation(*s, path, o);
  const std::string text = readFile(path);
  const std::string header = text.substr(0, text.find("\n\n"));
  for (const char* key :
       {"dimension: 4", "kinds: list domain domain domain", "space: left-posterior-superior", "space directions: none (",
        "Segmentation_MasterRepresentation:=Binary labelmap", "Segmentation_ContainedRepresentationNames:=Binary labelmap|",
        "Segmentation_ConversionParameters:=", "Segmentation_ReferenceImageExtentOffset:=0 0 0", "Segment0_ID:=Segment_1",
        "Segment0_Name:=Liver", "Segment1_Layer:=1", "Segment0_Extent:=0 4 1 5 1 4", "Segment2_LabelValue:=",
        "Segment0_Color:=0.80000000000000004 0.40000000000000002 0.29999999999999999", "Segment0_Tags:="})
    EXPECT_NE(header.find(key), std::string::npos) << key;
  EXPECT_EQ(io::detectFileKind(path), io::FileKind::Segmentation);
  fs::remove_all(dir);
}

TEST(SegmentationIO, ReadsSlicerStyleHeaderWithSourceRepresentationKey) {
  // A hand-written 3D Slicer-style file: newer key name, tags, auto flags.
  const auto dir = tempDir("segslicer");
  const std::string path = (dir / "s.seg.nrrd").string();
  std::string h =
      "NRRD0004\ntype: unsigned char\ndimension: 3\nspace: left-posterior-superior\nsizes: 2 2 2\n"
      "space directions: (1,0,0) (0,2,0) (0,0,3)\nkinds: domain domain domain\nencoding: raw\nspace origin: (5,6,7)\n"
      "Segment0_ID:=liver\nSegment0_Name:=Liver\nSegment0_Color:=1 0 0\nSegment0_LabelValue:=7\nSegment0_Layer:=0\n"
      "Segment0_Tags:=Segmentation.Status:inprogress|TerminologyEntry:x~y|\nSegment0_NameAutoGenerated:=1\n"
      "Segment0_ColorAutoGenerated:=0\nSegmentation_SourceRepresentation:=Binary labelmap\n"
      "Segmentation_ReferenceImageExtentOffset:=10 20 30\n\n";
  h += std::string("\x07\x00\x00\x07\x00\x00\x00\x07", 8);
  writeFile(path, h);
  auto s = io::readSegmentation(path);
  ASSERT_EQ(s->segments().size(), 1u);
  const Segment& seg = s->segments()[0];
  EXPECT_EQ(seg.id, "liver");
  EXPECT_EQ(seg.labelValue, 7);
  EXPECT_TRUE(seg.nameAutoGenerated);
  EXPECT_EQ(seg.tags.at("Segmentation.Status"), "inprogress");
  EXPECT_EQ(s->voxelCount("liver"), 3u);
  EXPECT_DOUBLE_EQ(s->geometry().spacing[1], 2.0);
  EXPECT_DOUBLE_EQ(s->geometry().origin[2], 7.0);
  fs::remove_all(dir);
}

TEST(SegmentationIO, PlainLabelmapRoundTrip) {
  auto s = vtkSmartPointer<SegmentationNode>::New();
  const int dims[3] = {8, 6, 5};
  s->setGrid(dims, obliqueGeometry());
  s->setSegmentMask(s->addSegment("A", {1, 0, 0}), box(dims, 0, 2));
  s->setSegmentMask(s->addSegment("B", {0, 1, 0}), box(dims, 4, 6));
  const auto dir = tempDir("seglabel");
  for (const char* name : {"l.nii.gz", "l.nrrd", "l.mha"}) {
    const std::string path = (dir / name).string();
    io::writeSegmentation(*s, path);
    auto r = io::readSegmentation(path);
    ASSERT_EQ(r->segments().size(), 2u) << name;
    EXPECT_EQ(r->segments()[0].name, "Label 1");
    EXPECT_EQ(r->voxelCount(r->segments()[0].id), s->voxelCount(s->segments()[0].id));
    EXPECT_EQ(r->voxelCount(r->segments()[1].id), s->voxelCount(s->segments()[1].id));
    io::SegmentationReadOptions only;
    only.labelValue = 2;
    auto b = io::readSegmentation(path, only);
    ASSERT_EQ(b->segments().size(), 1u);
    EXPECT_EQ(b->segments()[0].name, "Label 2");
    expectIOError([&] { io::SegmentationReadOptions o; o.labelValue = 9; io::readSegmentation(path, o); }, path, "label 9 not found");
  }
  fs::remove_all(dir);
}

TEST(SegmentationIO, OverlapCannotBePlainLabelmap) {
  auto s = twoLayerSegmentation();
  const auto dir = tempDir("segoverlap");
  const std::string path = (dir / "x.nii.gz").string();
  expectIOError([&] { io::writeSegmentation(*s, path); }, path, "overlap");
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

TEST(SegmentationIO, LargeLabelsAreRemappedPerLayer) {
  auto v = vtkSmartPointer<VolumeNode>::New();
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(20, 20, 2);
  img->AllocateScalars(VTK_INT, 1);
  auto* p = static_cast<int*>(img->GetScalarPointer());
  for (int i = 0; i < 800; ++i) p[i] = i < 300 ? 1000 + i : 0;  // 300 labels above 255
  v->setImageData(img, ImageGeometry{});
  const auto dir = tempDir("segbig");
  const std::string path = (dir / "big.nrrd").string();
  io::writeVolume(*v, path);
  auto s = io::readSegmentation(path);
  ASSERT_EQ(s->segments().size(), 300u);
  EXPECT_EQ(s->layerCount(), 2);
  EXPECT_EQ(s->segmentByName("Label 1000")->labelValue, 1);
  EXPECT_EQ(s->segmentByName("Label 1299")->layer, 1);
  EXPECT_EQ(s->voxelCount(s->segmentByName("Label 1299")->id), 1u);
  fs::remove_all(dir);
}

TEST(SegmentationIOShared, TotalSegmentatorLabelmap) {
  HEPATICA_REQUIRE_SHARED(path, "totalseg-ct/example_seg.nii.gz");
  io::SegmentationReadOptions o;
  o.labelValue = 5;
  auto liver = io::readSegmentation(path.string(), o);
  ASSERT_EQ(liver->segments().size(), 1u);
  EXPECT_EQ(liver->voxelCount(liver->segments()[0].id), 38634u);
  auto all = io::readSegmentation(path.string());
  EXPECT_GT(all->segments().size(), 5u);
  ASSERT_NE(all->segmentByName("Label 5"), nullptr);
  EXPECT_EQ(all->voxelCount(all->segmentByName("Label 5")->id), 38634u);
  // seg.nrrd round trip of real data.
  const auto dir = tempDir("segshared");
  io::writeSegmentation(*all, (dir / "all.seg.nrrd").string());
  auto back = io::readSegmentation((dir / "all.seg.nrrd").string());
  EXPECT_EQ(back->voxelCount(back->segmentByName("Label 5")->id), 38634u);
  fs::remove_all(dir);
}

} // namespace
