// hepatica-cli surface through the real executable: repair and remeshing of
// meshes, label input, refusal without --repair, genus refusal, bad input.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include "SurfaceShapes.h"
#include "TestData.h"
#include "cli/CliInputFiles.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "mesh/MeshTopology.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "cli/CliRunner.h"

namespace fs = std::filesystem;
using namespace hepatica;

using hepatica::test::CliRun;
using hepatica::test::cli;
using hepatica::test::slurp;

namespace {

vtkSmartPointer<vtkPolyData> holeySphere() {
  TriangleSoup s = soupFromPolyData(test::sphere(20, 48, 24));
  s.triangles.resize(s.triangles.size() - 30);
  return test::fromSoup(s);
}

/// A ball of label 3 and a box of label 1 on a 40^3 grid with 1.5 mm voxels.
std::string writeLabelmap(const fs::path& path) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(40, 40, 40);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* v = static_cast<std::uint8_t*>(img->GetScalarPointer());
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        const bool ball = std::hypot(i - 20.0, j - 20.0, k - 20.0) < 12;
        const bool box = i < 5 && j < 5 && k < 5;
        v[(k * 40 + j) * 40 + i] = ball ? 3 : box ? 1 : 0;
      }
  ImageGeometry g;
  g.spacing = {1.5, 1.5, 1.5};
  vtkNew<VolumeNode> volume;
  volume->setImageData(img, g);
  io::writeVolume(*volume, path.string());
  return path.string();
}

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }
} // namespace

TEST(SurfaceCli, Help) {
  CliRun r = cli("surface --help");
  EXPECT_EQ(r.code, 0);
  for (const char* option : {"--input", "--output", "--vertices", "--edge-length", "--repair", "--smooth", "--json"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST(SurfaceCli, DefectiveMeshIsRefusedWithoutRepair) {
  fs::path dir = test::tempDir("surface-refuse");
  const std::string in = test::writeMeshFile(holeySphere(), dir / "holey.vtk");
  CliRun r = cli("surface --quiet --input " + in + " --output " + (dir / "out.vtk").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("boundary edges"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--repair"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(in + ": "), std::string::npos) << "names the file: " << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.vtk"));
}

TEST(SurfaceCli, RepairAndRemeshWithReport) {
  fs::path dir = test::tempDir("surface-repair");
  const std::string in = test::writeMeshFile(holeySphere(), dir / "holey.obj");
  const fs::path out = dir / "out.vtp", json = dir / "r.json";
  CliRun r = cli("surface --quiet --repair --smooth 5 --vertices 3000 --input " + in + " --output " + out.string() +
                 " --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("hole"), std::string::npos) << r.out;
  const nlohmann::json j = readJson(json);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["closed"], true);
  EXPECT_NEAR(j["vertices"].get<double>(), 3000, 150);
  EXPECT_EQ(j["repair"]["holes_closed"], 1);
  EXPECT_TRUE(j["repair"]["fixes"].is_array());
  EXPECT_TRUE(j.contains("seconds"));
  const MeshTopology t = analyzeTopology(io::readModel(out.string())->polyData());
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 0);
  EXPECT_EQ(long(t.vertices), j["vertices"].get<long>());
}

TEST(SurfaceCli, CleanMeshNeedsNoRepairAndEdgeLengthWorks) {
  fs::path dir = test::tempDir("surface-clean");
  const std::string in = test::writeMeshFile(test::sphere(20, 48, 24), dir / "sphere.ply");
  CliRun r = cli("surface --quiet --edge-length 3 --input " + in + " --output " + (dir / "o.stl").string() +
                 " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["repaired"], false);
  EXPECT_EQ(j["remesh"]["edge_length"], 3.0);
  EXPECT_EQ(j["genus"], 0);
}

TEST(SurfaceCli, LabelInputBecomesASurface) {
  fs::path dir = test::tempDir("surface-label");
  const std::string in = writeLabelmap(dir / "labels.nrrd");
  CliRun r = cli("surface --quiet --label-value 3 --vertices 2000 --input " + in + " --output " +
                 (dir / "ball.vtk").string() + " --json " + (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = readJson(dir / "r.json");
  EXPECT_EQ(j["input_kind"], "label");
  EXPECT_EQ(j["genus"], 0);
  EXPECT_NEAR(j["vertices"].get<double>(), 2000, 100);
  // Ball of radius 12 voxels * 1.5 mm: 4/3 pi 18^3 = 24429 mm^3 (voxelised, smoothed).
  EXPECT_NEAR(j["volume"].get<double>(), 24429, 0.08 * 24429);
  // Label 0: every nonzero voxel, so two pieces; repair keeps the ball.
  r = cli("surface --quiet --repair --vertices 2000 --input " + in + " --output " + (dir / "all.vtk").string() +
          " --json " + (dir / "all.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(readJson(dir / "all.json")["repair"]["components_before"], 2);
  r = cli("surface --quiet --label-value 7 --input " + in + " --output " + (dir / "none.vtk").string());
  EXPECT_EQ(r.code, 2);
}

TEST(SurfaceCli, TorusIsRefusedWithGenus) {
  fs::path dir = test::tempDir("surface-torus");
  const std::string in = test::writeMeshFile(test::torus(), dir / "torus.vtk");
  CliRun r = cli("surface --quiet --repair --input " + in + " --output " + (dir / "o.vtk").string() + " --json " +
                 (dir / "r.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("genus 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(in + ": "), std::string::npos) << "names the file: " << r.err;
  const nlohmann::json j = readJson(dir / "r.json");
  EXPECT_NE(j["refused"].get<std::string>().find("genus 1"), std::string::npos);
  EXPECT_EQ(j["repair"]["genus"], 1);
}

TEST(SurfaceCli, BadArguments) {
  fs::path dir = test::tempDir("surface-bad");
  const std::string in = test::writeMeshFile(test::sphere(), dir / "s.vtk");
  EXPECT_EQ(cli("surface --input " + in + " --output " + (dir / "o.vtk").string() + " --vertices -3").code, 2);
  EXPECT_EQ(cli("surface --input " + (dir / "missing.vtk").string() + " --output o.vtk").code, 2);
  EXPECT_EQ(cli("surface --input " + in + " --output " + (dir / "o.vtk").string() +
                " --vertices 100 --edge-length 2").code,
            2);
  EXPECT_EQ(cli("surface --output o.vtk").code, 2);
}
