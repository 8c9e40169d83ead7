// hepatica-cli curve-model and project --refine-curves: a groove learned on
// four grooved ellipsoids pulls a curve projected 12 mm beside the source's
// groove into it; a missing model file and a missing curve are refused (exit 2).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CliRunner.h"
#include "TestData.h"
#include "cli/CliInputFiles.h"
#include "core/resection/GroovedEllipsoid.h"
#include "io/MarkupsIO.h"
#include "scene/MarkupsNode.h"

using namespace hepatica;
using hepatica::test::cli;
namespace fs = std::filesystem;
using Nodes = std::vector<vtkSmartPointer<MarkupsNode>>;

namespace {

void writeCurve(const fs::path& path, const std::vector<Vec3>& pts) {
  auto n = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
  n->setName("ligament");
  n->setType(MarkupsNode::Type::OpenCurve);
  for (const Vec3& p : pts) n->addPoint(p);
  io::writeMarkups(Nodes{n}, path.string());
}

/// The six extreme vertices (same ids on every grooved ellipsoid: one icosphere).
void writeLandmarks(const fs::path& path, const TriMesh& m) {
  auto n = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
  n->setName("landmarks");
  const TriMesh plain = test::ellipsoid(25, test::kA, test::kB, test::kC);
  for (int a = 0; a < 3; ++a) {
    Eigen::Index lo, hi;
    plain.V.col(a).minCoeff(&lo);
    plain.V.col(a).maxCoeff(&hi);
    for (Eigen::Index v : {lo, hi}) n->addPoint({m.V(v, 0), m.V(v, 1), m.V(v, 2)}, std::to_string(n->points().size() + 1));
  }
  io::writeMarkups(Nodes{n}, path.string());
}

std::string liver(const fs::path& dir, const std::string& name, double g, bool landmarks) {
  const test::Grooved l = test::groovedEllipsoid(g);
  test::writeMeshFile(l.mesh, dir / (name + ".vtk"));
  writeCurve(dir / (name + ".mrk.json"), l.groove);
  if (landmarks) writeLandmarks(dir / (name + "-lm.mrk.json"), l.mesh);
  return (dir / name).string();
}

double meanDistance(const fs::path& report) {
  return nlohmann::json::parse(test::slurp(report.string()))["curves"]["ligament"]["mean"].get<double>();
}

} // namespace

TEST(CurveModelCli, ALearnedGrooveRefinesAProjectionIntoTheSourcesGroove) {
  const fs::path dir = test::tempDir("cli-curve-model");
  std::string train = "curve-model --curve ligament --quiet --output " + (dir / "model.json").string();
  int k = 0;
  for (double g : {-30.0, -10.0, 15.0, 35.0}) {
    const std::string p = liver(dir, "annotated" + std::to_string(k++), g, false);
    train += " --annotated " + p + ".vtk," + p + ".mrk.json";
  }
  const auto t = cli(train + " --json " + (dir / "train.json").string());
  ASSERT_EQ(t.code, 0) << t.err;
  const std::string s = liver(dir, "source", 12.0, true), g = liver(dir, "target", 0.0, true);
  const std::string project = "project --source " + s + ".vtk --source-landmarks " + s + "-lm.mrk.json --target " + g +
                              ".vtk --target-landmarks " + g + "-lm.mrk.json --target-curves " + g +
                              ".mrk.json --source-curves " + s + ".mrk.json --quiet";
  const auto plain = cli(project + " --output " + (dir / "plain.mrk.json").string() + " --json " + (dir / "plain.json").string());
  ASSERT_EQ(plain.code, 0) << plain.err;
  const auto refined = cli(project + " --output " + (dir / "refined.mrk.json").string() + " --json " +
                           (dir / "refined.json").string() + " --refine-curves " + (dir / "model.json").string() +
                           " --refine-end-radius 15");
  ASSERT_EQ(refined.code, 0) << refined.err;
  const double before = meanDistance(dir / "plain.json"), after = meanDistance(dir / "refined.json");
  EXPECT_GT(before, 8.0);
  EXPECT_LT(after, 2.5) << "before " << before;
  const auto report = nlohmann::json::parse(test::slurp((dir / "refined.json").string()));
  EXPECT_EQ(report["curve_refinement"]["refined"], nlohmann::json::array({"ligament"}));
  EXPECT_EQ(io::readMarkups((dir / "refined.mrk.json").string()).front()->name(), "ligament");
}

TEST(CurveModelCli, BoostedTreesAndAWholeCurveShiftRefineANarrowCorridorIntoTheGroove) {
  const fs::path dir = test::tempDir("cli-curve-model-boosted");
  std::string train = "curve-model --curve ligament --quiet --boosted-rounds 40 --tree-depth 2 --output " +
                      (dir / "model.json").string();
  int k = 0;
  for (double g : {-30.0, -10.0, 15.0, 35.0}) {
    const std::string p = liver(dir, "annotated" + std::to_string(k++), g, false);
    train += " --annotated " + p + ".vtk," + p + ".mrk.json";
  }
  const auto t = cli(train);
  ASSERT_EQ(t.code, 0) << t.err;
  const auto model = nlohmann::json::parse(test::slurp((dir / "model.json").string()));
  EXPECT_EQ(model["models"][0]["kind"], "boosted-trees");
  EXPECT_EQ(model["models"][0]["trees"].size(), 40u);
  const std::string s = liver(dir, "source", 12.0, true), g = liver(dir, "target", 0.0, true);
  const std::string project = "project --source " + s + ".vtk --source-landmarks " + s + "-lm.mrk.json --target " + g +
                              ".vtk --target-landmarks " + g + "-lm.mrk.json --target-curves " + g +
                              ".mrk.json --source-curves " + s + ".mrk.json --quiet --refine-curves " +
                              (dir / "model.json").string() + " --refine-corridor 6 --refine-end-radius 0";
  const auto narrow = cli(project + " --output " + (dir / "narrow.mrk.json").string() + " --json " + (dir / "narrow.json").string());
  ASSERT_EQ(narrow.code, 0) << narrow.err;
  const auto moved = cli(project + " --refine-shift 20 --output " + (dir / "moved.mrk.json").string() + " --json " +
                         (dir / "moved.json").string());
  ASSERT_EQ(moved.code, 0) << moved.err;
  const double without = meanDistance(dir / "narrow.json"), with = meanDistance(dir / "moved.json");
  EXPECT_GT(without, 6.0);
  EXPECT_LT(with, 3.0) << "without the shift " << without;
  const auto report = nlohmann::json::parse(test::slurp((dir / "moved.json").string()));
  EXPECT_EQ(report["curve_refinement"]["shift_radius_mm"], 20.0);
  const auto negative = cli(project + " --refine-shift -1 --output " + (dir / "x.mrk.json").string());
  EXPECT_EQ(negative.code, 2);
  EXPECT_FALSE(fs::exists(dir / "x.mrk.json"));
}

TEST(CurveModelCli, MissingModelsAndCurvesAreRefused) {
  const fs::path dir = test::tempDir("cli-curve-model-bad");
  const std::string p = liver(dir, "annotated", 0.0, true);
  const auto noCurve = cli("curve-model --curve ridge --quiet --output " + (dir / "m.json").string() + " --annotated " + p +
                           ".vtk," + p + ".mrk.json");
  EXPECT_EQ(noCurve.code, 2);
  EXPECT_NE(noCurve.err.find("no curve named 'ridge'"), std::string::npos) << noCurve.err;
  EXPECT_FALSE(fs::exists(dir / "m.json"));
  const auto noModel = cli("project --source " + p + ".vtk --source-landmarks " + p + "-lm.mrk.json --target " + p +
                           ".vtk --target-landmarks " + p + "-lm.mrk.json --target-curves " + p + ".mrk.json --output " +
                           (dir / "o.mrk.json").string() + " --quiet --refine-curves " + (dir / "absent.json").string());
  EXPECT_EQ(noModel.code, 2);
  EXPECT_NE(noModel.err.find("absent.json"), std::string::npos) << noModel.err;
}
