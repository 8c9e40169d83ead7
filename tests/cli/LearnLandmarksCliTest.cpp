// hepatica-cli learn-landmarks: points annotated on rigid copies of a surface
// land on the known vertices of the new liver; its own landmarks can lead the
// output; malformed --annotated and a missing label are refused (exit 2).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CliRunner.h"
#include "TestData.h"
#include "cli/CliInputFiles.h"
#include "core/mapping/MappingTestMeshes.h"
#include "io/MarkupsIO.h"
#include "scene/MarkupsNode.h"

using namespace hepatica;
using hepatica::test::cli;
namespace fs = std::filesystem;
using Nodes = std::vector<vtkSmartPointer<MarkupsNode>>;

namespace {

void writePoints(const fs::path& path, const std::vector<Vec3>& pts, const std::vector<std::string>& labels) {
  auto n = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
  n->setName("points");
  for (size_t i = 0; i < pts.size(); ++i) n->addPoint(pts[i], labels[i]);
  io::writeMarkups(Nodes{n}, path.string());
}

Vec3 at(const TriMesh& m, Eigen::Index v) { return {m.V(v, 0), m.V(v, 1), m.V(v, 2)}; }

/// The new liver and two rigid copies annotated at the copies' images of
/// vertices 40 and 900; returns the command line without --output.
std::string copiesCase(const fs::path& dir) {
  const TriMesh shape = test::ellipsoid(12, 80, 60, 45);
  std::vector<Eigen::Index> lm;
  for (int a = 0; a < 3; ++a) {
    Eigen::Index lo, hi;
    shape.V.col(a).minCoeff(&lo);
    shape.V.col(a).maxCoeff(&hi);
    lm.push_back(lo), lm.push_back(hi);
  }
  const std::vector<std::string> lmLabels{"1", "2", "3", "4", "5", "6"};
  auto landmarks = [&](const TriMesh& m) {
    std::vector<Vec3> p;
    for (Eigen::Index v : lm) p.push_back(at(m, v));
    return p;
  };
  test::writeMeshFile(shape, dir / "liver.vtk");
  writePoints(dir / "liver-lm.mrk.json", landmarks(shape), lmLabels);
  std::string cmd = "learn-landmarks --liver " + (dir / "liver.vtk").string() + " --landmarks " +
                    (dir / "liver-lm.mrk.json").string();
  const std::vector<Eigen::Matrix3d> rotations{
      Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix(),
      Eigen::AngleAxisd(-1.1, Eigen::Vector3d(1, -0.4, 0.5).normalized()).toRotationMatrix()};
  for (size_t i = 0; i < rotations.size(); ++i) {
    TriMesh copy = shape;
    for (Eigen::Index v = 0; v < copy.V.rows(); ++v)
      copy.V.row(v) = (rotations[i] * shape.V.row(v).transpose()).transpose() + Eigen::RowVector3d(10.0 * double(i), 5, -20);
    const std::string n = "copy" + std::to_string(i);
    test::writeMeshFile(copy, dir / (n + ".vtk"));
    writePoints(dir / (n + "-lm.mrk.json"), landmarks(copy), lmLabels);
    writePoints(dir / (n + "-ann.mrk.json"), {at(copy, 40), at(copy, 900)}, {"ligament-top", "ligament-bottom"});
    cmd += " --annotated " + (dir / (n + ".vtk")).string() + "," + (dir / (n + "-lm.mrk.json")).string() + "," +
           (dir / (n + "-ann.mrk.json")).string();
  }
  return cmd;
}

} // namespace

TEST(LearnLandmarksCli, AnnotationsOfRigidCopiesLandOnTheKnownVertices) {
  const fs::path dir = test::tempDir("cli-learn-landmarks");
  const std::string base = copiesCase(dir);
  const auto r = cli(base + " --output " + (dir / "out.mrk.json").string() + " --with-landmarks --json " +
                     (dir / "r.json").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto nodes = io::readMarkups((dir / "out.mrk.json").string());
  ASSERT_EQ(nodes.size(), 1u);
  ASSERT_EQ(nodes[0]->pointCount(), 8); // 6 own landmarks, then the 2 learned points
  const TriMesh shape = test::ellipsoid(12, 80, 60, 45);
  EXPECT_EQ(nodes[0]->point(0).label, "1");
  EXPECT_EQ(nodes[0]->point(6).label, "ligament-top");
  EXPECT_EQ(nodes[0]->point(7).label, "ligament-bottom");
  const Vec3 top = nodes[0]->point(6).position, bottom = nodes[0]->point(7).position;
  const Vec3 wantTop = at(shape, 40), wantBottom = at(shape, 900);
  EXPECT_LT(std::hypot(top[0] - wantTop[0], top[1] - wantTop[1], top[2] - wantTop[2]), 0.5);
  EXPECT_LT(std::hypot(bottom[0] - wantBottom[0], bottom[1] - wantBottom[1], bottom[2] - wantBottom[2]), 0.5);
  std::ifstream in(dir / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_EQ(j["points"][0]["votes"].get<int>(), 2);
  EXPECT_EQ(j["points"][0]["vertex"].get<int>(), 40);
  EXPECT_EQ(j["annotated_livers"].get<int>(), 2);
  EXPECT_TRUE(j["failures"].empty());
}

TEST(LearnLandmarksCli, RefusesMalformedAnnotatedLiversAndMissingLabels) {
  const fs::path dir = test::tempDir("cli-learn-landmarks-bad");
  const std::string base = copiesCase(dir);
  const std::string out = " --output " + (dir / "out.mrk.json").string() + " --quiet";
  const auto two = cli(base + " --annotated " + (dir / "copy0.vtk").string() + "," + (dir / "copy0-lm.mrk.json").string() + out);
  EXPECT_EQ(two.code, 2);
  EXPECT_NE(two.err.find("MESH,LANDMARKS,POINTS"), std::string::npos) << two.err;
  writePoints(dir / "copy1-ann.mrk.json", {{0, 0, 0}}, {"ligament-top"}); // lacks ligament-bottom
  const auto missing = cli(base + out);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("copy1-ann.mrk.json"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("ligament-bottom"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "out.mrk.json"));
}
