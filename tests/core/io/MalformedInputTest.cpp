// Every reader on malformed files generated here: each must throw IOError
// naming the file, never crash or return empty data.
#include <filesystem>

#include <gtest/gtest.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkCellArray.h>

#include "IoTestUtil.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SceneBundle.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"

namespace fs = std::filesystem;
using namespace hepatica;
using namespace hepatica::test;

namespace {

class Malformed : public ::testing::Test {
protected:
  void SetUp() override { dir = tempDir("malformed"); }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name, const std::string& bytes) {
    const std::string p = (dir / name).string();
    writeFile(p, bytes);
    return p;
  }
  fs::path dir;
};

const std::string kNrrd2D = "NRRD0004\ntype: short\ndimension: 2\nsizes: 4 4\nencoding: raw\nendian: little\n\n" + std::string(32, '\0');

TEST_F(Malformed, Volumes) {
  auto read = [](const std::string& p) { return [p] { io::readVolume(p); }; };
  const std::string missing = (dir / "missing.nii.gz").string();
  expectIOError(read(missing), missing, "file not found");
  std::string p = file("empty.nrrd", "");
  expectIOError(read(p), p, "empty file");
  p = file("garbage.nrrd", "hello world, not a header\n");
  expectIOError(read(p), p);
  p = file("garbage.nii", std::string(400, 'x'));
  expectIOError(read(p), p);
  p = file("garbage.mha", "ObjectType = Image\nNDims = banana\n");
  expectIOError(read(p), p);
  p = file("flat.nrrd", kNrrd2D);
  expectIOError(read(p), p, "2D image");
  p = file("five.nrrd", "NRRD0004\ntype: uchar\ndimension: 5\nsizes: 2 2 2 2 2\nencoding: raw\n\n" + std::string(32, '\0'));
  expectIOError(read(p), p, "only 3D");
  p = file("huge.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\nendian: little\n\n");
  expectIOError(read(p), p, "exceeds the limit");
  p = file("short.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 10 10 10\nencoding: raw\nendian: little\n\n" + std::string(100, '\0'));
  expectIOError(read(p), p);
  p = file("x.xyz", "data");
  expectIOError(read(p), p, "supported");
  // Truncated NIfTI: a valid file cut after the header.
  p = (dir / "cut.nii").string();
  io::WriteOptions plain;
  plain.compress = false;
  io::writeVolume(*patternVolume(VTK_SHORT), p, plain);
  writeFile(p, readFile(p).substr(0, 352 + 20));
  expectIOError(read(p), p, "truncated file (expected 240 bytes of voxel data, found 20)");
  // Truncated gzip stream.
  p = (dir / "cut.nii.gz").string();
  io::writeVolume(*patternVolume(VTK_FLOAT), p);
  writeFile(p, readFile(p).substr(0, 60));
  expectIOError(read(p), p);
  const std::string notDicom = (dir / "nodicom").string();
  fs::create_directories(notDicom);
  file("nodicom/a.txt", "text");
  expectIOError(read(notDicom), notDicom, "no DICOM series");
}

TEST_F(Malformed, Segmentations) {
  auto read = [](const std::string& p) { return [p] { io::readSegmentation(p); }; };
  const std::string missing = (dir / "missing.seg.nrrd").string();
  expectIOError(read(missing), missing, "file not found");
  std::string p = file("bad.seg.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                                        "Segment0_ID:=a\nSegment0_Layer:=5\n\n" + std::string(8, '\1'));
  expectIOError(read(p), p, "layer 5");
  p = file("float.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 1 1 2\nencoding: ascii\n\n0.5 1\n");
  expectIOError(read(p), p, "non-integer");
  p = file("flat.nrrd", kNrrd2D);
  expectIOError(read(p), p, "2D image");
  p = file("empty.seg.nrrd", "");
  expectIOError(read(p), p, "empty file");
  p = file("seg.vtk", "x");
  expectIOError(read(p), p, "supported");
}

vtkSmartPointer<vtkPolyData> triangle(double x) {
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->InsertNextPoint(x, 0, 0), pts->InsertNextPoint(1, 0, 0), pts->InsertNextPoint(0, 1, 0);
  mesh->SetPoints(pts);
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  vtkIdType ids[3] = {0, 1, 2};
  polys->InsertNextCell(3, ids);
  mesh->SetPolys(polys);
  return mesh;
}

TEST_F(Malformed, Meshes) {
  auto read = [](const std::string& p) { return [p] { io::readModel(p); }; };
  const std::string missing = (dir / "missing.vtk").string();
  expectIOError(read(missing), missing, "file not found");
  for (const char* ext : {".vtk", ".vtp", ".stl", ".obj", ".ply"}) {
    std::string p = file(std::string("empty") + ext, "");
    expectIOError(read(p), p, "empty file");
    p = file(std::string("garbage") + ext, "\x01\x02 this is not a mesh at all \xff\xfe\n");
    expectIOError(read(p), p);
  }
  std::string p = file("cut.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n1 2 3 4\n");
  expectIOError(read(p), p);
  p = file("badcell.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 99\n");
  expectIOError(read(p), p);
  p = file("badface.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expectIOError(read(p), p);
  p = file("huge.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 4000000000000 float\n");
  expectIOError(read(p), p);
  p = file("huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  expectIOError(read(p), p);
  p = file("huge.stl", std::string(80, ' ') + std::string("\xff\xff\xff\x7f", 4) + std::string(50, '\0'));
  expectIOError(read(p), p);
  // NaN coordinates, written by VTK itself (binary keeps the NaN).
  p = (dir / "nan.vtk").string();
  vtkNew<vtkPolyDataWriter> w;
  w->SetInputData(triangle(std::nan("")));
  w->SetFileTypeToBinary();
  w->SetFileName(p.c_str());
  w->Write();
  expectIOError(read(p), p, "NaN");
  p = file("x.3ds", "x");
  expectIOError(read(p), p, "supported: .vtk, .vtp, .stl, .obj, .ply");
}

TEST_F(Malformed, Markups) {
  auto read = [](const std::string& p) { return [p] { io::readMarkups(p); }; };
  const std::string missing = (dir / "missing.mrk.json").string();
  expectIOError(read(missing), missing, "file not found");
  std::string p = file("empty.mrk.json", "");
  expectIOError(read(p), p, "empty file");
  p = file("bad.mrk.json", "{\"markups\": [");
  expectIOError(read(p), p, "invalid JSON");
  p = file("nolist.mrk.json", "{\"x\": 1}");
  expectIOError(read(p), p, "no \"markups\" list");
  p = file("roi.mrk.json", "{\"markups\": [{\"type\": \"ROI\"}]}");
  expectIOError(read(p), p, "unsupported markups type");
  p = file("pos.mrk.json", "{\"markups\": [{\"type\": \"Fiducial\", \"controlPoints\": [{\"position\": [1, 2]}]}]}");
  expectIOError(read(p), p, "3 numbers");
  p = file("type.mrk.json", "{\"markups\": [{\"type\": 5}]}");
  expectIOError(read(p), p);
  p = file("status.mrk.json", "{\"markups\": [{\"type\": \"Curve\", \"controlPoints\": [{\"position\": [1, 2, 3], \"positionStatus\": \"maybe\"}]}]}");
  expectIOError(read(p), p, "maybe");
  p = file("plane.mrk.json", "{\"markups\": [{\"type\": \"Plane\", \"controlPoints\": [{}, {}, {}, {}]}]}");
  expectIOError(read(p), p, "too many");
  p = file("cs.mrk.json", "{\"markups\": [{\"type\": \"Fiducial\", \"coordinateSystem\": \"XYZ\"}]}");
  expectIOError(read(p), p, "coordinateSystem");
  p = file("hdr.csv", "name,a,b\n");
  expectIOError(read(p), p, "header");
  p = file("num.csv", "label,x,y,z\nA,1,two,3\n");
  expectIOError(read(p), p, "line 2");
  p = file("fields.csv", "label,x,y,z\nA,1,2\n");
  expectIOError(read(p), p, "expected 4 fields");
}

TEST_F(Malformed, SceneBundles) {
  auto scene = vtkSmartPointer<Scene>::New();
  auto load = [&](const std::string& p) { return [&scene, p] { io::loadScene(*scene, p); }; };
  fs::create_directories(dir / "s");
  std::string s = (dir / "s").string();
  expectIOError(load(s), (dir / "s" / "scene.json").string(), "not a scene bundle");
  file("s/scene.json", "{\"format\": \"hepatica-scene\", \"version\": 1, \"nodes\": [{\"properties\": {\"kind\": \"Alien\", \"id\": \"A1\"}}]}");
  expectIOError(load(s), s, "unknown node kind");
  file("s/scene.json", "{\"format\": \"hepatica-scene\", \"version\": 1, \"nodes\": [{\"properties\": {\"kind\": \"Model\", \"id\": \"M1\"}, \"dataFile\": \"../../etc/passwd\"}]}");
  expectIOError(load(s), s, "invalid data file name");
  file("s/scene.json", "{\"format\": \"hepatica-scene\", \"version\": 1, \"nodes\": [{\"properties\": {\"kind\": \"Model\", \"id\": \"M1\"}, \"dataFile\": \"M1.vtp\"}]}");
  expectIOError(load(s), (dir / "s" / "M1.vtp").string(), "file not found");
  file("s/scene.json", "{\"format\": \"hepatica-scene\", \"version\": 99, \"nodes\": []}");
  expectIOError(load(s), s, "newer");
  file("s/scene.json", "{\"format\": \"hepatica-scene\", \"version\": 1, \"nodes\": [{\"properties\": {\"kind\": \"Transform\", \"id\": \"T\", \"name\": 5}}]}");
  expectIOError(load(s), s);
  std::string z = file("e.zip", "");
  expectIOError(load(z), z);
  EXPECT_EQ(scene->nodeCount(), 0u);
}

} // namespace
