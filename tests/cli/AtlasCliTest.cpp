// hepatica-cli atlas: the atlas of similar copies of one shape is that shape
// up to similarity, with its landmarks for project --reference; a liver that
// cannot be mapped or lacks a landmark label is refused in the report while
// the others make the atlas; bad option values exit 2; the atlas and its
// landmarks are the reference liver of project; annotations of its livers are
// fused on it and learned from it by learn-landmarks.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CliRunner.h"
#include "TestData.h"
#include "cli/CliInputFiles.h"
#include "core/mapping/MappingTestMeshes.h"
#include "io/MarkupsIO.h"
#include "mapping/MappingPipeline.h"
#include "resection/SurfaceGeodesic.h"
#include "scene/MarkupsNode.h"

using namespace hepatica;
using hepatica::test::cli;
namespace fs = std::filesystem;
using Nodes = std::vector<vtkSmartPointer<MarkupsNode>>;

namespace {

void writeLandmarks(const fs::path& path, const TriMesh& m, const std::vector<int>& ids, std::vector<std::string> labels) {
  auto n = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
  n->setName("landmarks");
  for (size_t i = 0; i < ids.size(); ++i) n->addPoint({m.V(ids[i], 0), m.V(ids[i], 1), m.V(ids[i], 2)}, labels[i]);
  io::writeMarkups(Nodes{n}, path.string());
}

const std::vector<std::string> kLabels{"1", "2", "3", "4", "5", "6"};

/// Three similar copies of a liver-like shape (the first unmoved) and their landmarks; returns "--livers ... --landmarks ...".
std::string copies(const fs::path& dir, const TriMesh& shape, const std::string& extraLiver = {},
                   const std::string& extraLandmarks = {}) {
  const std::vector<int> lm = test::axisExtremes(shape);
  const std::vector<std::pair<Eigen::Matrix3d, double>> motions{
      {Eigen::Matrix3d::Identity(), 1.0},
      {Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix(), 1.2},
      {Eigen::AngleAxisd(-1.0, Eigen::Vector3d(1, 0.4, -0.2).normalized()).toRotationMatrix(), 0.85}};
  std::string livers = " --livers", landmarks = " --landmarks";
  for (size_t i = 0; i < motions.size(); ++i) {
    TriMesh m = shape;
    for (Eigen::Index v = 0; v < m.V.rows(); ++v)
      m.V.row(v) = (motions[i].second * motions[i].first * shape.V.row(v).transpose()).transpose() +
                   Eigen::RowVector3d(20.0 * double(i), -10, 5);
    const std::string n = "copy" + std::to_string(i);
    test::writeMeshFile(m, dir / (n + ".vtk"));
    writeLandmarks(dir / (n + ".mrk.json"), m, lm, kLabels);
    livers += " " + (dir / (n + ".vtk")).string(), landmarks += " " + (dir / (n + ".mrk.json")).string();
  }
  if (!extraLiver.empty()) livers += " " + extraLiver, landmarks += " " + extraLandmarks;
  return livers + landmarks;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

} // namespace

TEST(AtlasCli, SimilarCopiesGiveTheShapeAndUnusableLiversAreRefused) {
  const fs::path dir = test::tempDir("cli-atlas");
  const TriMesh shape = test::liverLike(12);
  // A torus cannot be mapped to the sphere; a copy whose landmark file lacks label 6.
  test::writeMeshFile(test::torus(24, 12, 60, 20), dir / "torus.vtk");
  writeLandmarks(dir / "torus.mrk.json", test::torus(24, 12, 60, 20), {0, 1, 2, 3, 4, 5}, kLabels);
  const std::string args = copies(dir, shape, (dir / "torus.vtk").string() + " " + (dir / "copy1.vtk").string(),
                                  (dir / "torus.mrk.json").string() + " " + (dir / "short.mrk.json").string());
  writeLandmarks(dir / "short.mrk.json", shape, {0, 1, 2, 3, 4}, kLabels);
  const auto r = cli("atlas" + args + " --template " + (dir / "copy0.vtk").string() + " --iterations 1 --output " +
                     (dir / "atlas.vtk").string() + " --output-landmarks " + (dir / "atlas.mrk.json").string() +
                     " --json " + (dir / "r.json").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = readJson(dir / "r.json");
  EXPECT_EQ(j["used"].get<int>(), 3);
  EXPECT_EQ(j["refused"].get<int>(), 2);
  ASSERT_EQ(j["livers"].size(), 5u);
  EXPECT_FALSE(j["livers"][3]["used"].get<bool>());
  EXPECT_NE(j["livers"][3]["reason"].get<std::string>().find("torus.vtk"), std::string::npos) << j["livers"][3];
  EXPECT_NE(j["livers"][4]["reason"].get<std::string>().find("no landmark labelled '6'"), std::string::npos)
      << j["livers"][4];
  for (int i = 0; i < 3; ++i) EXPECT_LT(j["livers"][i]["mean_distance_mm"].get<double>(), 1e-3) << i;
  EXPECT_EQ(j["iterations"].get<int>(), 1);
  EXPECT_NE(j["template"].get<std::string>().find("copy0.vtk"), std::string::npos);

  // The atlas is the shape up to similarity, at the copies' mean size.
  const TriMesh atlas = readMappingMesh((dir / "atlas.vtk").string()).mesh;
  ASSERT_EQ(atlas.vertexCount(), shape.vertexCount());
  const Eigen::Matrix4d T = Eigen::umeyama(Eigen::Matrix3Xd(atlas.V.transpose()), Eigen::Matrix3Xd(shape.V.transpose()), true);
  const Eigen::Matrix3Xd moved = (T.topLeftCorner<3, 3>() * atlas.V.transpose()).colwise() + T.topRightCorner<3, 1>();
  EXPECT_LT((moved - shape.V.transpose()).colwise().norm().maxCoeff(), 1e-3);
  EXPECT_NEAR(std::cbrt(T.topLeftCorner<3, 3>().determinant()), 3.0 / (1.0 + 1.2 + 0.85), 1e-4);
  const auto lm = io::readMarkups((dir / "atlas.mrk.json").string());
  ASSERT_EQ(lm.size(), 1u);
  ASSERT_EQ(lm[0]->pointCount(), 6);
  EXPECT_EQ(lm[0]->point(5).label, "6");
}

TEST(AtlasCli, BadOptionValuesExitTwo) {
  const fs::path dir = test::tempDir("cli-atlas-bad");
  const std::string args = copies(dir, test::liverLike(8));
  const std::string out = " --output " + (dir / "atlas.vtk").string() + " --quiet";
  const auto one = cli("atlas --livers " + (dir / "copy0.vtk").string() + out);
  EXPECT_EQ(one.code, 2);
  EXPECT_NE(one.err.find("at least two livers"), std::string::npos) << one.err;
  const auto count = cli("atlas" + args + " " + (dir / "copy0.mrk.json").string() + out);
  EXPECT_EQ(count.code, 2);
  EXPECT_NE(count.err.find("4 files for 3 livers"), std::string::npos) << count.err;
  const auto iterations = cli("atlas" + args + " --iterations 0" + out);
  EXPECT_EQ(iterations.code, 2);
  const auto tmpl = cli("atlas" + args + " --template nowhere.vtk" + out);
  EXPECT_EQ(tmpl.code, 2);
  EXPECT_NE(tmpl.err.find("nowhere.vtk"), std::string::npos) << tmpl.err;
  EXPECT_FALSE(fs::exists(dir / "atlas.vtk"));
}

TEST(AtlasCli, TheAtlasIsTheReferenceLiverOfProject) {
  const fs::path dir = test::tempDir("cli-atlas-project");
  const TriMesh shape = test::ellipsoid(12, 80, 60, 45);
  const std::string args = copies(dir, shape);
  ASSERT_EQ(cli("atlas" + args + " --iterations 1 --output " + (dir / "atlas.vtk").string() + " --output-landmarks " +
                (dir / "atlas.mrk.json").string() + " --quiet")
                .code,
            0);
  // A curve between two landmarks on copy 1, and the same curve on copy 0 (the copies keep the vertex order).
  const std::vector<int> lm = test::axisExtremes(shape);
  auto curveFile = [&](const std::string& mesh, const fs::path& out) {
    const TriMesh m = readMappingMesh((dir / mesh).string()).mesh;
    const SurfaceGraph g(m);
    auto at = [&](int v) { return Vec3{m.V(v, 0), m.V(v, 1), m.V(v, 2)}; };
    auto n = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
    n->setName("LHV");
    n->setType(MarkupsNode::Type::OpenCurve);
    for (const Vec3& p : g.shortestPath(at(lm[0]), at(lm[4]))) n->addPoint(p);
    io::writeMarkups(Nodes{n}, out.string());
  };
  curveFile("copy1.vtk", dir / "tc.mrk.json");
  curveFile("copy0.vtk", dir / "sc.mrk.json");
  const auto r = cli("project --source " + (dir / "copy0.vtk").string() + " --source-landmarks " +
                     (dir / "copy0.mrk.json").string() + " --target " + (dir / "copy1.vtk").string() +
                     " --target-landmarks " + (dir / "copy1.mrk.json").string() + " --target-curves " +
                     (dir / "tc.mrk.json").string() + " --source-curves " + (dir / "sc.mrk.json").string() +
                     " --reference " + (dir / "atlas.vtk").string() + " --reference-landmarks " +
                     (dir / "atlas.mrk.json").string() + " --output " + (dir / "pc.mrk.json").string() + " --json " +
                     (dir / "r.json").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = readJson(dir / "r.json");
  EXPECT_EQ(j["route"], "reference");
  EXPECT_LT(j["curves"]["LHV"]["mean"].get<double>(), 0.5) << j.dump();
}

TEST(AtlasCli, AnnotationsAreFusedOnTheAtlasAndLearnedFromIt) {
  const fs::path dir = test::tempDir("cli-atlas-annotations");
  const TriMesh shape = test::liverLike(12);
  const std::string args = copies(dir, shape);
  std::string ann = " --annotations";
  for (int i = 0; i < 3; ++i) {
    const TriMesh m = readMappingMesh((dir / ("copy" + std::to_string(i) + ".vtk")).string()).mesh;
    writeLandmarks(dir / ("ann" + std::to_string(i) + ".mrk.json"), m, {17, 900}, {"top", "bottom"});
    ann += " " + (dir / ("ann" + std::to_string(i) + ".mrk.json")).string();
  }
  const std::string out = " --output " + (dir / "atlas.vtk").string() + " --output-landmarks " +
                          (dir / "atlas.mrk.json").string() + " --iterations 1 --quiet";
  const auto r = cli("atlas" + args + ann + " --output-annotations " + (dir / "atlas-ann.mrk.json").string() + out +
                     " --json " + (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = readJson(dir / "r.json");
  ASSERT_EQ(j["annotations"].size(), 2u);
  EXPECT_EQ(j["annotations"][0]["label"], "top");
  EXPECT_EQ(j["annotations"][0]["vertex"].get<int>(), 17);
  EXPECT_EQ(j["annotations"][1]["vertex"].get<int>(), 900);
  EXPECT_EQ(j["annotations"][0]["votes"].get<int>(), 3);
  // The atlas as the one annotated liver of learn-landmarks: the points land on a copy's same vertices.
  const auto l = cli("learn-landmarks --liver " + (dir / "copy2.vtk").string() + " --landmarks " +
                     (dir / "copy2.mrk.json").string() + " --annotated " + (dir / "atlas.vtk").string() + "," +
                     (dir / "atlas.mrk.json").string() + "," + (dir / "atlas-ann.mrk.json").string() + " --output " +
                     (dir / "learned.mrk.json").string() + " --json " + (dir / "l.json").string() + " --quiet");
  ASSERT_EQ(l.code, 0) << l.err;
  const nlohmann::json lj = readJson(dir / "l.json");
  EXPECT_EQ(lj["points"][0]["vertex"].get<int>(), 17);
  EXPECT_EQ(lj["points"][1]["vertex"].get<int>(), 900);
  // Annotations need their output, and one file per liver.
  EXPECT_EQ(cli("atlas" + args + ann + out).code, 2);
  const auto count = cli("atlas" + args + " --annotations " + (dir / "ann0.mrk.json").string() + " --output-annotations " +
                         (dir / "x.mrk.json").string() + out);
  EXPECT_EQ(count.code, 2);
  EXPECT_NE(count.err.find("1 files for 3 livers"), std::string::npos) << count.err;
}
