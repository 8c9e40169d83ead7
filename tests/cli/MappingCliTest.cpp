// hepatica-cli map and register through the real executable: reports,
// outputs, landmark alignment, refusal of bad meshes and landmark sets.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <sys/wait.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "TestData.h"
#include "cli/CliInputFiles.h"
#include "core/mapping/MappingTestMeshes.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "landmarks/LandmarkTemplate.h"
#include "mapping/MappingPipeline.h"
#include "mesh/SurfaceLocator.h"
#include "resection/ResectionPaths.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "cli/CliRunner.h"

namespace fs = std::filesystem;
using namespace hepatica;

using hepatica::test::CliRun;
using hepatica::test::cli;
using hepatica::test::slurp;

namespace {

// Landmarks at the extreme vertices of a mesh along fixed directions, labelled 1..6.
std::string writeLandmarks(const TriMesh& m, const fs::path& path, const std::vector<std::string>& labels) {
  const double dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0.5, 0.5, 0.7}, {-0.3, 0.4, -0.8}};
  std::vector<std::string> names;
  Matrix3Xr pts(Eigen::Index(labels.size()), 3);
  for (size_t i = 0; i < labels.size(); ++i) {
    Eigen::Index best;
    (m.V * Eigen::Vector3d(dirs[i][0], dirs[i][1], dirs[i][2]).normalized()).maxCoeff(&best);
    pts.row(Eigen::Index(i)) = m.V.row(best);
  }
  writeLandmarkFile(path.string(), "landmarks", labels, pts);
  return path.string();
}

TriMesh twisted(const TriMesh& m) {
  TriMesh t = m;
  for (Eigen::Index i = 0; i < t.V.rows(); ++i) {
    const double x = t.V(i, 0), y = t.V(i, 1), z = t.V(i, 2), a = 0.008 * x;
    t.V.row(i) << 1.1 * x, std::cos(a) * y - std::sin(a) * z, std::sin(a) * y + std::cos(a) * z;
  }
  return t;
}
} // namespace

TEST(MappingCliTest, MapWritesSphereAndReport) {
  const fs::path dir = test::tempDir("map-cli");
  const TriMesh liver = test::liverLike(16);
  const std::string mesh = test::writeMeshFile(liver, dir / "liver.vtp");
  const std::string lm = writeLandmarks(liver, dir / "liver.mrk.json", {"1", "2", "3", "4", "5"});
  const CliRun r = cli("map --mesh " + mesh + " --landmarks " + lm + " --output " + (dir / "sphere.vtp").string() +
                       " --json " + (dir / "report.json").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(dir / "report.json"));
  for (const char* key : {"vertices", "angle_distortion_mean_deg", "angle_distortion_sd_deg", "area_distortion_mean",
                          "flipped_triangles", "landmark_mismatch_before", "landmark_mismatch_after", "seconds"})
    EXPECT_TRUE(report.contains(key)) << key;
  EXPECT_EQ(report["vertices"], liver.vertexCount());
  EXPECT_EQ(report["flipped_triangles"], 0);
  EXPECT_LT(report["angle_distortion_mean_deg"].get<double>(), 3.0);
  auto sphere = io::readModel((dir / "sphere.vtp").string());
  ASSERT_EQ(sphere->polyData()->GetNumberOfPoints(), liver.vertexCount());
  double x[3];
  sphere->polyData()->GetPoint(17, x);
  EXPECT_NEAR(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), 1.0, 1e-9);
  EXPECT_TRUE(fs::exists(dir / "sphere.landmarks.mrk.json"));
  EXPECT_EQ(io::readMarkups((dir / "sphere.landmarks.mrk.json").string()).at(0)->pointCount(), 5);
}

TEST(MappingCliTest, MapAlignsToTargetLandmarksOnTheSphere) {
  const fs::path dir = test::tempDir("map-cli-target");
  const TriMesh source = test::liverLike(16), target = twisted(source);
  const std::string labels[] = {"1", "2", "3", "4", "5", "6"};
  const std::vector<std::string> l(std::begin(labels), std::end(labels));
  ASSERT_EQ(cli("map --mesh " + test::writeMeshFile(target, dir / "t.vtp") + " --landmarks " + writeLandmarks(target, dir / "t.mrk.json", l) +
                " --output " + (dir / "ts.vtp").string() + " --quiet").code, 0);
  const CliRun r = cli("map --mesh " + test::writeMeshFile(source, dir / "s.vtp") + " --landmarks " + writeLandmarks(source, dir / "s.mrk.json", l) +
                       " --target-landmarks " + (dir / "ts.landmarks.mrk.json").string() + " --output " + (dir / "ss.vtp").string() +
                       " --json - --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["flipped_triangles"], 0);
  EXPECT_LT(report["landmark_mismatch_after"].get<double>(), 0.01 * report["landmark_mismatch_before"].get<double>());
}

TEST(MappingCliTest, MapRefusesTorusAndOpenMesh) {
  const fs::path dir = test::tempDir("map-cli-bad");
  CliRun r = cli("map --mesh " + test::writeMeshFile(test::torus(24, 12), dir / "torus.vtp") + " --output " + (dir / "o.vtp").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("genus 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("surface --repair"), std::string::npos) << r.err;
  r = cli("map --mesh " + test::writeMeshFile(test::openSphere(6), dir / "open.vtp") + " --output " + (dir / "o.vtp").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("boundary edges"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.vtp"));
}

TEST(MappingCliTest, RegisterWritesOutputsAndAlignsLandmarks) {
  const fs::path dir = test::tempDir("register-cli");
  const TriMesh source = test::liverLike(16), target = twisted(source);
  const std::vector<std::string> labels{"1", "2", "3", "4", "5", "6"};
  const std::string args = "register --source " + test::writeMeshFile(source, dir / "s.vtp") + " --source-landmarks " +
                           writeLandmarks(source, dir / "s.mrk.json", labels) + " --target " + test::writeMeshFile(target, dir / "t.vtp") +
                           " --target-landmarks " + writeLandmarks(target, dir / "t.mrk.json", labels) + " --quiet";
  const CliRun r = cli(args + " --output-dir " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"source_sphere.vtp", "target_sphere.vtp", "registered_source.vtp", "report.json"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const auto report = nlohmann::json::parse(slurp(dir / "out" / "report.json"));
  EXPECT_EQ(report["flipped_triangles"], 0);
  EXPECT_LT(report["landmark_mismatch_after"].get<double>(), 0.01 * report["sphere_mean_edge_length"].get<double>());
  EXPECT_LT(report["registration"]["distance_to_target_max"].get<double>(), 1e-6);
  auto registered = io::readModel((dir / "out" / "registered_source.vtp").string());
  EXPECT_EQ(registered->polyData()->GetNumberOfPoints(), source.vertexCount());

  const CliRun subset = cli(args + " --output-dir " + (dir / "out2").string() + " --landmark-subset 1,2,3,4 --gamma 5 --json -");
  ASSERT_EQ(subset.code, 0) << subset.err;
  EXPECT_EQ(nlohmann::json::parse(subset.out)["landmarks"].size(), 4u);
}

TEST(MappingCliTest, RegisterRefusesBadLandmarkSets) {
  const fs::path dir = test::tempDir("register-cli-bad");
  const TriMesh source = test::liverLike(8);
  const std::string base = "register --source " + test::writeMeshFile(source, dir / "s.vtp") + " --target " +
                           test::writeMeshFile(source, dir / "t.vtp") + " --output-dir " + (dir / "out").string();
  const std::string a = writeLandmarks(source, dir / "a.mrk.json", {"1", "2", "3", "4"});
  const std::string b = writeLandmarks(source, dir / "b.mrk.json", {"1", "2", "3", "X"});
  CliRun r = cli(base + " --source-landmarks " + a + " --target-landmarks " + b);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("mismatched landmark sets"), std::string::npos) << r.err;
  r = cli(base + " --source-landmarks " + a + " --target-landmarks " + a + " --landmark-subset 1,2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("at least 3"), std::string::npos) << r.err;
}

namespace {
/// Sum of the data-count attributes of the histogram bins in `svg`.
double binCountSum(const std::string& svg, int& bins) {
  const std::regex bin("class=\"bin\" data-count=\"([0-9.e+-]+)\"");
  double sum = 0;
  bins = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), bin); it != std::sregex_iterator(); ++it, ++bins)
    sum += std::stod((*it)[1]);
  return sum;
}
} // namespace

TEST(MappingCliTest, MapWritesTheAngleDistortionHistogram) {
  const fs::path dir = test::tempDir("map-cli-plot");
  const TriMesh liver = test::liverLike(12);
  const std::string mesh = test::writeMeshFile(liver, dir / "liver.vtp");
  CliRun r = cli("map --quiet --mesh " + mesh + " --output " + (dir / "s.vtp").string() + " --distortion-plot " +
                 (dir / "angles.svg").string() + " --json " + (dir / "report.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(dir / "report.json"));
  const std::string svg = slurp(dir / "angles.svg");
  int bins = 0;
  // Every corner is counted once (differences beyond ±30° in the end bins).
  EXPECT_DOUBLE_EQ(binCountSum(svg, bins), 3.0 * liver.faceCount());
  EXPECT_EQ(bins, int(report["angle_histogram"]["counts"].size()));
  EXPECT_NE(svg.find("liver.vtp: mean"), std::string::npos);
  for (const char* tick : {">-30<", ">0<", ">30<"}) EXPECT_NE(svg.find(tick), std::string::npos) << tick;

  r = cli("map --quiet --mesh " + mesh + " --output " + (dir / "s2.vtp").string() + " --distortion-plot " +
          (dir / "angles.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat png = cv::imread((dir / "angles.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 2 * 460);

  r = cli("map --quiet --mesh " + mesh + " --output " + (dir / "s3.vtp").string() + " --distortion-plot " +
          (dir / "angles.pdf").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("angles.pdf: unknown plot format"), std::string::npos) << r.err;
}

TEST(MappingCliTest, RegisterPlotsBothMaps) {
  const fs::path dir = test::tempDir("register-cli-plot");
  const TriMesh source = test::liverLike(16), target = twisted(source);
  const std::vector<std::string> labels{"1", "2", "3", "4", "5", "6"};
  const CliRun r = cli("register --quiet --plots --source " + test::writeMeshFile(source, dir / "s.vtp") + " --source-landmarks " +
                       writeLandmarks(source, dir / "s.mrk.json", labels) + " --target " + test::writeMeshFile(target, dir / "t.vtp") +
                       " --target-landmarks " + writeLandmarks(target, dir / "t.mrk.json", labels) + " --output-dir " +
                       (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string svg = slurp(dir / "out" / "angle_distortion.svg");
  int bins = 0;
  EXPECT_DOUBLE_EQ(binCountSum(svg, bins), 2 * 3.0 * source.faceCount());
  EXPECT_NE(svg.find("source (aligned): mean"), std::string::npos);
  EXPECT_NE(svg.find("target: mean"), std::string::npos);
  EXPECT_FALSE(cv::imread((dir / "out" / "angle_distortion.png").string()).empty());
  const auto report = nlohmann::json::parse(slurp(dir / "out" / "report.json"));
  EXPECT_NE(std::find(report["outputs"].begin(), report["outputs"].end(), "angle_distortion.png"),
            report["outputs"].end());
}

// Regression: on a coarse mesh (1,002 vertices) the twisted target used to
// leave one triangle folded after FLASH and the CLI exited 1 with
// "internal error".
TEST(MappingCliTest, RegisterCoarseMeshIsFoldFree) {
  const fs::path dir = test::tempDir("register-cli-coarse");
  const TriMesh source = test::liverLike(10), target = twisted(source);
  const std::vector<std::string> labels{"1", "2", "3", "4", "5", "6"};
  const CliRun r = cli("register --quiet --source " + test::writeMeshFile(source, dir / "s.vtp") + " --source-landmarks " +
                       writeLandmarks(source, dir / "s.mrk.json", labels) + " --target " + test::writeMeshFile(target, dir / "t.vtp") +
                       " --target-landmarks " + writeLandmarks(target, dir / "t.mrk.json", labels) + " --output-dir " +
                       (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(slurp(dir / "out" / "report.json"));
  EXPECT_EQ(report["flipped_triangles"], 0);
  EXPECT_LT(report["landmark_mismatch_after"].get<double>(), 0.01 * report["sphere_mean_edge_length"].get<double>());
}

// Landmarks whose labels are swapped pairwise on the target do not
// correspond, and their alignment leaves no room for the map's fixed pole.
// Since session 9 FLASH tries poles at the largest empty caps and then a
// rotation-only alignment: the closest fold-free map is returned, with the
// unmet landmarks named and the advice to check their labels (never
// "internal error", never a folded map).
TEST(MappingCliTest, RegisterWithNonCorrespondingLandmarksGivesTheClosestFoldFreeMapAndSaysSo) {
  const fs::path dir = test::tempDir("register-cli-folded");
  const TriMesh source = test::liverLike(8);
  const CliRun r = cli("register --quiet --source " + test::writeMeshFile(source, dir / "s.vtp") + " --source-landmarks " +
                       writeLandmarks(source, dir / "s.mrk.json", {"1", "2", "3", "4", "5", "6"}) + " --target " +
                       test::writeMeshFile(source, dir / "t.vtp") + " --target-landmarks " +
                       writeLandmarks(source, dir / "t.mrk.json", {"2", "1", "4", "3", "6", "5"}) + " --output-dir " +
                       (dir / "out").string() + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("landmarks not met"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("check their labels"), std::string::npos) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["flipped_triangles"], 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "registered_source.vtp"));
}

// A pleated sphere (a crease folds the cotangent map) needs the conformal
// map's positive-weight retry: `map` and `register` say so in their reports
// (harmonic_flips, raised_edge_weights, for both maps of `register`), and
// `register` names the step that made FLASH's map (flash_repair) and the
// landmarks it left out (none here: the same landmarks on the same mesh).
TEST(MappingCliTest, ReportsTheConformalRetryAndTheFlashRepair) {
  const fs::path dir = test::tempDir("map-cli-retry");
  const TriMesh pleat = test::sphereWithPleat();
  const std::string mesh = test::writeMeshFile(pleat, dir / "pleat.vtp");
  const CliRun m = cli("map --quiet --mesh " + mesh + " --output " + (dir / "sphere.vtp").string() + " --json -");
  ASSERT_EQ(m.code, 0) << m.err;
  const auto mapReport = nlohmann::json::parse(m.out);
  EXPECT_GT(mapReport["harmonic_flips"].get<int>(), 0) << mapReport.dump();
  EXPECT_GT(mapReport["raised_edge_weights"].get<int>(), 0);
  EXPECT_EQ(mapReport["flipped_triangles"], 0);
  EXPECT_FALSE(mapReport.contains("flash_repair")) << "no FLASH without target landmarks";

  const std::vector<std::string> labels{"1", "2", "3", "4", "5", "6"};
  const std::string lm = writeLandmarks(pleat, dir / "pleat.mrk.json", labels);
  const CliRun r = cli("register --quiet --source " + mesh + " --source-landmarks " + lm + " --target " + mesh +
                       " --target-landmarks " + lm + " --output-dir " + (dir / "out").string() + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_GT(report["harmonic_flips"].get<int>(), 0) << report.dump();
  EXPECT_GT(report["raised_edge_weights"].get<int>(), 0);
  EXPECT_EQ(report["target_map"]["harmonic_flips"], report["harmonic_flips"]);
  EXPECT_EQ(report["target_map"]["raised_edge_weights"], report["raised_edge_weights"]);
  EXPECT_EQ(report["flash_repair"], "local repair");
  EXPECT_TRUE(report["left_out_landmarks"].is_array());
  EXPECT_TRUE(report["left_out_landmarks"].empty());
  EXPECT_TRUE(report["unmet_landmarks"].empty());
  EXPECT_EQ(report["flipped_triangles"], 0);
}

// A mesh whose only defect is local (a duplicated triangle) is repaired, with
// a message and the "repairs" report field; a clean mesh reports no repair; a
// (numerically) zero-area triangle is refused, naming the file.
TEST(MappingCliTest, MapRepairsLocalDefectsAndSaysSo) {
  const fs::path dir = test::tempDir("map-cli-repair");
  const TriMesh clean = test::liverLike(10);
  TriMesh duplicated = clean;
  duplicated.F.conservativeResize(clean.F.rows() + 1, 3);
  duplicated.F.row(clean.F.rows()) = clean.F.row(7);
  TriMesh flat = clean;
  flat.V.row(flat.F(3, 2)) = 0.5 * (flat.V.row(flat.F(3, 0)) + flat.V.row(flat.F(3, 1)));

  CliRun r = cli("map --quiet --mesh " + test::writeMeshFile(clean, dir / "clean.vtp") + " --output " + (dir / "c.vtp").string() +
                 " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["repairs"].empty());
  EXPECT_EQ(r.err.find("needed cleaning"), std::string::npos) << r.err;

  r = cli("map --quiet --mesh " + test::writeMeshFile(duplicated, dir / "dup.vtp") + " --output " + (dir / "o.vtp").string() + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dup.vtp needed cleaning (repaired: "), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_NE(report["repairs"].dump().find("duplicate faces removed"), std::string::npos) << report["repairs"].dump();
  EXPECT_EQ(report["faces"], clean.faceCount());
  EXPECT_EQ(report["flipped_triangles"], 0);

  r = cli("map --quiet --mesh " + test::writeMeshFile(flat, dir / "flat.vtp") + " --output " + (dir / "f.vtp").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("flat.vtp: mesh has 1 degenerate (zero-area) triangles"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "f.vtp"));
}

// Defects whose repair would change the shape are refused, naming the file,
// the defect and the surface repair.
TEST(MappingCliTest, MapRefusesTwoComponents) {
  const fs::path dir = test::tempDir("map-cli-two");
  const TriMesh a = test::liverLike(6);
  TriMesh two = a;
  two.V.conservativeResize(2 * a.V.rows(), 3);
  two.V.bottomRows(a.V.rows()) = a.V.rowwise() + Eigen::RowVector3d(500, 0, 0);
  two.F.conservativeResize(2 * a.F.rows(), 3);
  two.F.bottomRows(a.F.rows()) = a.F.array() + int(a.V.rows());
  const CliRun r = cli("map --quiet --mesh " + test::writeMeshFile(two, dir / "two.vtp") + " --output " + (dir / "o.vtp").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("two.vtp"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 components"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("surface --repair"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.vtp"));
}

// A landmark away from the surface is snapped to the nearest vertex with a
// warning naming it.
TEST(MappingCliTest, MapWarnsAboutLandmarksOffTheMesh) {
  const fs::path dir = test::tempDir("map-cli-snap");
  const TriMesh liver = test::liverLike(10);
  Matrix3Xr pts(3, 3);
  pts << liver.V.row(0), liver.V.row(100), 1.5 * liver.V.row(200); // the blob is star-shaped about the origin
  writeLandmarkFile((dir / "lm.mrk.json").string(), "lm", {"a", "b", "far"}, pts);
  const CliRun r = cli("map --quiet --mesh " + test::writeMeshFile(liver, dir / "l.vtp") + " --landmarks " + (dir / "lm.mrk.json").string() +
                       " --output " + (dir / "o.vtp").string() + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: landmark 'far' is"), std::string::npos) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["warnings"].size(), 1u);
}

// The promise of docs/mapping.md: on a mesh that needs no repair, map and
// register keep the input's vertices and triangles in their order, so
// per-vertex data line up with the input.
TEST(MappingCliTest, MapAndRegisterKeepTheInputsVertexAndTriangleOrder) {
  const fs::path dir = test::tempDir("map-cli-order");
  const TriMesh source = test::liverLike(12), target = twisted(source);
  vtkSmartPointer<vtkPolyData> poly = toPolyData(source);
  vtkNew<vtkIntArray> index;
  index->SetName("InputIndex");
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) index->InsertNextValue(int(i));
  poly->GetPointData()->AddArray(index);
  const std::string mesh = test::writeMeshFile(poly, dir / "s.vtp");
  const auto sameOrder = [&](const fs::path& file) {
    const auto model = io::readModel(file.string());
    vtkPolyData* out = model->polyData();
    ASSERT_EQ(out->GetNumberOfPoints(), poly->GetNumberOfPoints()) << file;
    ASSERT_EQ(out->GetNumberOfPolys(), poly->GetNumberOfPolys()) << file;
    const TriMesh m = fromPolyData(out);
    EXPECT_TRUE((m.F.array() == source.F.array()).all()) << file << ": the triangles in the input's order";
    auto* kept = vtkIntArray::SafeDownCast(out->GetPointData()->GetArray("InputIndex"));
    ASSERT_TRUE(kept) << file << ": the input's point arrays are carried";
    for (vtkIdType i = 0; i < kept->GetNumberOfValues(); ++i) ASSERT_EQ(kept->GetValue(i), i) << file;
  };
  CliRun r = cli("map --quiet --mesh " + mesh + " --output " + (dir / "sphere.vtp").string() + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["repairs"].empty());
  sameOrder(dir / "sphere.vtp");
  const std::vector<std::string> labels{"1", "2", "3", "4", "5", "6"};
  r = cli("register --quiet --source " + mesh + " --source-landmarks " + writeLandmarks(source, dir / "s.mrk.json", labels) +
          " --target " + test::writeMeshFile(target, dir / "t.vtp") + " --target-landmarks " +
          writeLandmarks(target, dir / "t.mrk.json", labels) + " --output-dir " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  sameOrder(dir / "out" / "source_sphere.vtp");
  const TriMesh registered = fromPolyData(io::readModel((dir / "out" / "registered_source.vtp").string())->polyData());
  EXPECT_TRUE((registered.F.array() == source.F.array()).all()) << "the registered source has the source's triangles";
}

// hepatica-cli landmarks: the Landmarks module's proposal as a file that map
// and register read; --compare reports the distance to hand-placed ones.
TEST(MappingCliTest, LandmarksProposesATemplateOnTheSurfaceForMapAndRegister) {
  const fs::path dir = test::tempDir("landmarks-cli");
  const TriMesh liver = test::liverLike(16);
  const std::string mesh = test::writeMeshFile(liver, dir / "liver.vtp");
  const std::string out = (dir / "liver.mrk.json").string();
  CliRun r = cli("landmarks --quiet --mesh " + mesh + " --output " + out + " --json " + (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(dir / "r.json"));
  EXPECT_EQ(report["template"], "hepatectomy-11");
  ASSERT_EQ(report["landmarks"].size(), 11u);
  const int proposed = report["proposed"].get<int>();
  EXPECT_GE(proposed, 3);
  auto lists = io::readMarkups(out);
  ASSERT_EQ(lists.size(), 1u);
  ASSERT_EQ(lists[0]->pointCount(), 11);
  const SurfaceLocator surface(toPolyData(liver));
  int defined = 0;
  for (int i = 0; i < lists[0]->pointCount(); ++i) {
    const ControlPoint& p = lists[0]->point(i);
    EXPECT_EQ(p.label, std::to_string(i + 1));
    if (p.status != PositionStatus::Defined) continue;
    ++defined;
    EXPECT_LT(surface.closest(p.position).distance, 1e-6) << "landmark " << p.label << " lies on the surface";
  }
  EXPECT_EQ(defined, proposed);

  // Compared with themselves the proposals are 0 mm away.
  r = cli("landmarks --quiet --mesh " + mesh + " --output " + (dir / "again.mrk.json").string() + " --compare " + out +
          " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto compared = nlohmann::json::parse(r.out);
  EXPECT_EQ(compared["distance_to_placed_mm"].size(), size_t(proposed));
  EXPECT_NEAR(compared["distance_to_placed_mean_mm"].get<double>(), 0.0, 1e-9);

  // map reads them (the landmarks' sphere positions are written beside the sphere).
  r = cli("map --quiet --mesh " + mesh + " --landmarks " + out + " --output " + (dir / "sphere.vtp").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(io::readMarkups((dir / "sphere.landmarks.mrk.json").string()).at(0)->pointCount(), proposed);

  r = cli("landmarks --quiet --mesh " + mesh + " --output " + (dir / "x.mrk.json").string() + " --template nope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("hepatectomy-11"), std::string::npos) << "lists the built-in templates: " << r.err;
  r = cli("landmarks --quiet --mesh " + (dir / "missing.vtp").string() + " --output " + (dir / "x.mrk.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.vtp"), std::string::npos) << r.err;
}

// --paths: the landmarks on the resection paths are placed at the paths'
// ends (the LHV curve's superior end is landmark 3, its inferior end 4); a
// file that holds no curve is refused with its name.
TEST(MappingCliTest, LandmarksOnTheResectionPathsArePlacedFromThePathFiles) {
  const fs::path dir = test::tempDir("landmarks-paths-cli");
  const TriMesh liver = test::liverLike(16);
  const std::string mesh = test::writeMeshFile(liver, dir / "liver.vtp");
  Eigen::Index top, bottom;
  liver.V.col(2).maxCoeff(&top);
  liver.V.col(2).minCoeff(&bottom);
  SurfaceCurve lhv;
  lhv.name = "LHV";
  lhv.points = {vertexPosition(liver, int(bottom)), vertexPosition(liver, int(top))}; // drawn bottom up
  io::writeMarkups(std::vector<vtkSmartPointer<MarkupsNode>>{curveToMarkups(lhv)}, (dir / "LHV.mrk.json").string());
  const std::string out = (dir / "liver.mrk.json").string();
  // hepatectomy-11 with 3-5, 7-9 at the paths' ends (the session-9 rule), as a template file.
  nlohmann::json ends = toJson(*builtInLandmarkTemplate("hepatectomy-11"));
  const std::set<std::string> superior{"3", "5", "8"};
  for (auto& l : ends["landmarks"]) {
    const std::string path = l.contains("fromPath") ? l["fromPath"]["path"].get<std::string>() : "";
    if (path == "LHV" || path == "MHV" || path == "RHV")
      l["fromPath"] = {{"path", path}, {"at", superior.count(l["label"].get<std::string>()) ? "superior" : "inferior"}};
  }
  const std::string templateFile = (dir / "ends.landmarks.json").string();
  std::ofstream(templateFile) << ends.dump();
  // The sides (superior, inferior) are read in the proposals' frame: the
  // file's axes here (auto reads this synthetic shape in its shape frame).
  CliRun r = cli("landmarks --quiet --frame patient --template " + templateFile + " --mesh " + mesh + " --output " + out +
                 " --paths " + (dir / "LHV.mrk.json").string() + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["from_paths"], 2);
  EXPECT_EQ(report["landmarks"][2]["vertex"], int(top));
  EXPECT_EQ(report["landmarks"][3]["vertex"], int(bottom));
  EXPECT_NE(report["landmarks"][7]["note"].get<std::string>().find("no RHV path given"), std::string::npos);
  const auto lists = io::readMarkups(out);
  auto near = [](const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) < 1e-6; };
  EXPECT_TRUE(near(lists.at(0)->point(2).position, vertexPosition(liver, int(top))));
  EXPECT_TRUE(near(lists.at(0)->point(3).position, vertexPosition(liver, int(bottom))));

  r = cli("landmarks --quiet --mesh " + mesh + " --output " + (dir / "x.mrk.json").string() + " --paths " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("liver.mrk.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a curve"), std::string::npos) << r.err;
}

// --frame shape: a turned and moved copy of the surface gets the same
// vertices; the report says which frame was used; an unknown frame is refused.
TEST(MappingCliTest, LandmarksInTheShapeFrameAreTheSameVerticesOnATurnedCopy) {
  const fs::path dir = test::tempDir("landmarks-frame-cli");
  const TriMesh liver = test::liverLike(16);
  TriMesh turned = liver;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.2, Eigen::Vector3d(1, -2, 3).normalized()).toRotationMatrix();
  for (Eigen::Index i = 0; i < turned.V.rows(); ++i)
    turned.V.row(i) = (R * liver.V.row(i).transpose() + Eigen::Vector3d(30, -20, 90)).transpose();
  auto vertices = [&](const TriMesh& m, const std::string& name, const std::string& frame) {
    const std::string mesh = test::writeMeshFile(m, dir / (name + ".vtp"));
    const CliRun r = cli("landmarks --quiet --mesh " + mesh + " --frame " + frame + " --output " +
                         (dir / (name + ".mrk.json")).string() + " --json -");
    EXPECT_EQ(r.code, 0) << r.err;
    const auto report = nlohmann::json::parse(r.out);
    EXPECT_EQ(report["frame"], frame);
    std::vector<int> v;
    for (const auto& l : report["landmarks"]) v.push_back(l.value("vertex", -1));
    return v;
  };
  const std::vector<int> a = vertices(liver, "liver", "shape"), b = vertices(turned, "turned", "shape");
  ASSERT_EQ(a.size(), 11u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, vertices(turned, "turned-patient", "patient")) << "the patient frame reads the turned file's axes";

  const CliRun bad = cli("landmarks --quiet --mesh " + (dir / "liver.vtp").string() + " --frame ras --output " +
                         (dir / "x.mrk.json").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--frame"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "x.mrk.json"));
}
