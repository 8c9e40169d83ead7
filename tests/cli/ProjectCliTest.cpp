// hepatica-cli project: curves of a rotated, moved copy of a surface
// projected back land on the original's curves; names kept; bad input exit 2;
// --anchor-notch puts a curve's notch end on the source's proposed notch.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CliRunner.h"
#include "TestData.h"
#include "cli/CliInputFiles.h"
#include "core/mapping/MappingTestMeshes.h"
#include "io/MarkupsIO.h"
#include "io/SegmentationIO.h"
#include "io/ModelIO.h"
#include "resection/LiverGrid.h"
#include "resection/projection/NotchAnchoredCurve.h"
#include "resection/SurfaceGeodesic.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VectorMath.h"

using namespace hepatica;
using hepatica::test::cli;
namespace fs = std::filesystem;
using Nodes = std::vector<vtkSmartPointer<MarkupsNode>>;

namespace {


vtkSmartPointer<MarkupsNode> markups(const std::string& name, MarkupsNode::Type type, const std::vector<Vec3>& pts,
                                     const std::vector<std::string>& labels = {}) {
  auto n = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
  n->setName(name);
  n->setType(type);
  for (size_t i = 0; i < pts.size(); ++i) n->addPoint(pts[i], labels.empty() ? std::string() : labels[i]);
  return n;
}

/// A liver-like ellipsoid and its rotated copy, six extreme-point landmarks,
/// curves LHV and RHV on both; returns the project command line without
/// --source-curves and the point count of the target LHV.
std::pair<std::string, size_t> rotatedCopyCase(const fs::path& dir) {
  const TriMesh source = test::ellipsoid(12, 80, 60, 45);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  TriMesh target = source;
  for (Eigen::Index i = 0; i < target.V.rows(); ++i) target.V.row(i) = (R * source.V.row(i).transpose()).transpose();
  test::writeMeshFile(source, dir / "source.vtk");
  test::writeMeshFile(target, dir / "target.vtk");
  std::vector<int> lm;
  for (int a = 0; a < 3; ++a) {
    Eigen::Index lo, hi;
    source.V.col(a).minCoeff(&lo);
    source.V.col(a).maxCoeff(&hi);
    lm.push_back(int(lo)), lm.push_back(int(hi));
  }
  auto at = [](const TriMesh& m, int v) { return Vec3{m.V(v, 0), m.V(v, 1), m.V(v, 2)}; };
  std::vector<Vec3> ls, lt;
  std::vector<std::string> labels;
  for (size_t i = 0; i < lm.size(); ++i) ls.push_back(at(source, lm[i])), lt.push_back(at(target, lm[i])), labels.push_back(std::to_string(i + 1));
  io::writeMarkups(Nodes{markups("L", MarkupsNode::Type::PointList, ls, labels)}, (dir / "sl.mrk.json").string());
  io::writeMarkups(Nodes{markups("L", MarkupsNode::Type::PointList, lt, labels)}, (dir / "tl.mrk.json").string());
  const SurfaceGraph gs(source), gt(target);
  const auto lhvT = gt.shortestPath(at(target, lm[0]), at(target, lm[4])), rhvT = gt.shortestPath(at(target, lm[1]), at(target, lm[3]));
  const auto lhvS = gs.shortestPath(at(source, lm[0]), at(source, lm[4])), rhvS = gs.shortestPath(at(source, lm[1]), at(source, lm[3]));
  io::writeMarkups(Nodes{markups("LHV", MarkupsNode::Type::OpenCurve, lhvT), markups("RHV", MarkupsNode::Type::OpenCurve, rhvT)},
                   (dir / "tc.mrk.json").string());
  io::writeMarkups(Nodes{markups("LHV", MarkupsNode::Type::OpenCurve, lhvS), markups("RHV", MarkupsNode::Type::OpenCurve, rhvS)},
                   (dir / "sc.mrk.json").string());
  const std::string base = "project --source " + (dir / "source.vtk").string() + " --source-landmarks " +
                           (dir / "sl.mrk.json").string() + " --target " + (dir / "target.vtk").string() +
                           " --target-landmarks " + (dir / "tl.mrk.json").string() + " --target-curves " +
                           (dir / "tc.mrk.json").string() + " --output " + (dir / "pc.mrk.json").string();
  return {base, lhvT.size()};
}

/// A third rigid copy as the reference liver, its landmarks labelled like
/// the others' (only the first `labelCount`); returns the extra options.
std::string referenceCase(const fs::path& dir, size_t labelCount = 6) {
  const TriMesh source = test::ellipsoid(12, 80, 60, 45);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-1.1, Eigen::Vector3d(1, -0.4, 0.5).normalized()).toRotationMatrix();
  TriMesh reference = source;
  for (Eigen::Index i = 0; i < reference.V.rows(); ++i)
    reference.V.row(i) = (R * source.V.row(i).transpose()).transpose() + Eigen::RowVector3d(-15, 60, 5);
  test::writeMeshFile(reference, dir / "reference.vtk");
  std::vector<Vec3> pts;
  std::vector<std::string> labels;
  for (int a = 0; a < 3; ++a) {
    Eigen::Index lo, hi;
    source.V.col(a).minCoeff(&lo);
    source.V.col(a).maxCoeff(&hi);
    for (Eigen::Index v : {lo, hi}) pts.push_back({reference.V(v, 0), reference.V(v, 1), reference.V(v, 2)});
  }
  pts.resize(labelCount);
  for (size_t i = 0; i < labelCount; ++i) labels.push_back(std::to_string(i + 1));
  io::writeMarkups(Nodes{markups("L", MarkupsNode::Type::PointList, pts, labels)}, (dir / "rl.mrk.json").string());
  return " --reference " + (dir / "reference.vtk").string() + " --reference-landmarks " + (dir / "rl.mrk.json").string();
}

} // namespace

TEST(ProjectCli, CurvesOfARotatedCopyLandOnTheOriginal) {
  const fs::path dir = test::tempDir("cli-project");
  const auto [base, lhvPoints] = rotatedCopyCase(dir);
  const auto r = cli(base + " --source-curves " + (dir / "sc.mrk.json").string() + " --json " + (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* name : {"LHV", "RHV"}) {
    ASSERT_TRUE(j["curves"].contains(name)) << j.dump();
    EXPECT_LT(j["curves"][name]["mean"].get<double>(), 0.5);
    for (const char* key : {"max", "min", "rms"}) EXPECT_TRUE(j["curves"][name].contains(key));
  }
  EXPECT_LT(j["average"]["max"].get<double>(), 2.0);
  const auto out = io::readMarkups((dir / "pc.mrk.json").string());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0]->name(), "LHV");
  EXPECT_EQ(out[1]->name(), "RHV");
  EXPECT_EQ(out[0]->pointCount(), int(lhvPoints));
  // Fewer landmarks (a subset) still run; bad input exits with 2.
  EXPECT_EQ(cli(base + " --landmark-subset 1,2,3,5 --quiet").code, 0);
  auto other = io::readMarkups((dir / "sc.mrk.json").string());
  other[0]->setName("Other");
  io::writeMarkups(Nodes{other[0]}, (dir / "other.mrk.json").string());
  auto bad = cli(base + " --source-curves " + (dir / "other.mrk.json").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("matched by name"), std::string::npos) << bad.err;
  EXPECT_EQ(cli(base + " --landmark-subset 1,2,99").code, 2);
  bad = cli(base + " --landmark-subset all --landmark-subset 1,2,99");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("'99'"), std::string::npos) << bad.err;
  bad = cli(base + " --chart " + (dir / "c.svg").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--source-curves"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "c.svg"));
  bad = cli("project --source " + (dir / "missing.vtk").string() + " --source-landmarks a --target b --target-landmarks c "
            "--target-curves d --output e.mrk.json");
  EXPECT_EQ(bad.code, 2);
}

TEST(ProjectCli, TwoLandmarkSubsetsInOneRunWithAChart) {
  const fs::path dir = test::tempDir("cli-project-subsets");
  const std::string base = rotatedCopyCase(dir).first + " --quiet --source-curves " + (dir / "sc.mrk.json").string() +
                           " --landmark-subset all --landmark-subset 1,2,3,5";
  const auto r = cli(base + " --json " + (dir / "r.json").string() + " --chart " + (dir / "c.svg").string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("subsets")) << j.dump();
  for (const char* subset : {"all", "1,2,3,5"}) {
    ASSERT_TRUE(j["subsets"].contains(subset)) << j.dump();
    for (const char* name : {"LHV", "RHV"}) {
      ASSERT_TRUE(j["subsets"][subset]["curves"].contains(name)) << j.dump();
      EXPECT_LT(j["subsets"][subset]["curves"][name]["mean"].get<double>(), 2.0);
    }
    EXPECT_TRUE(j["subsets"][subset]["average"].contains("rms"));
  }
  // The top-level keys stay those of the first subset.
  EXPECT_EQ(j["curves"], j["subsets"]["all"]["curves"]);
  EXPECT_EQ(j["landmarks"].size(), 6u);
  EXPECT_EQ(j["subsets"]["1,2,3,5"]["landmarks"].size(), 4u);
  std::ifstream svgIn(dir / "c.svg");
  const std::string svg((std::istreambuf_iterator<char>(svgIn)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(svg.empty());
  for (const char* text : {"LHV", "RHV", "all mean", "1,2,3,5 rms"}) EXPECT_NE(svg.find(text), std::string::npos) << text;
  size_t bars = 0;
  for (size_t p = svg.find("class=\"bar\""); p != std::string::npos; p = svg.find("class=\"bar\"", p + 1)) ++bars;
  EXPECT_EQ(bars, 8u); // 2 curves x 2 subsets x (mean, rms)
  ASSERT_EQ(cli(base + " --chart " + (dir / "c.png").string()).code, 0);
  std::ifstream pngIn(dir / "c.png", std::ios::binary);
  char magic[8] = {};
  pngIn.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(fs::file_size(dir / "c.png"), 1000u);
}

TEST(ProjectCli, ThroughAReferenceLiverWithTwoSubsets) {
  const fs::path dir = test::tempDir("cli-project-reference");
  const std::string base = rotatedCopyCase(dir).first + " --quiet --source-curves " + (dir / "sc.mrk.json").string();
  const auto r = cli(base + referenceCase(dir) + " --landmark-subset all --landmark-subset 1,2,3,5 --json " +
                     (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("through the reference"), std::string::npos) << r.out;
  std::ifstream in(dir / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["route"], "reference");
  EXPECT_EQ(j["reference"], (dir / "reference.vtk").string());
  for (const char* subset : {"all", "1,2,3,5"})
    for (const char* name : {"LHV", "RHV"}) {
      ASSERT_TRUE(j["subsets"][subset]["curves"].contains(name)) << j.dump();
      EXPECT_LT(j["subsets"][subset]["curves"][name]["mean"].get<double>(), 0.5) << subset << " " << name;
    }
  EXPECT_EQ(j["subsets"]["1,2,3,5"]["landmarks"].size(), 4u);
  const auto out = io::readMarkups((dir / "pc.mrk.json").string());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0]->name(), "LHV");
  // Without --reference the route is reported as direct.
  ASSERT_EQ(cli(base + " --json " + (dir / "d.json").string()).code, 0);
  std::ifstream din(dir / "d.json");
  EXPECT_EQ(nlohmann::json::parse(din)["route"], "direct");
}

TEST(ProjectCli, ReferenceRefusals) {
  const fs::path dir = test::tempDir("cli-project-reference-bad");
  const std::string base = rotatedCopyCase(dir).first + " --quiet";
  const std::string ref = referenceCase(dir, 5); // label 6 missing on the reference
  auto bad = cli(base + " --reference " + (dir / "reference.vtk").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("needs --reference-landmarks"), std::string::npos) << bad.err;
  bad = cli(base + ref);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("rl.mrk.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("'6'"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "pc.mrk.json"));
  // A subset the reference has is fine.
  EXPECT_EQ(cli(base + ref + " --landmark-subset 1,2,3,4,5").code, 0);
  EXPECT_TRUE(fs::exists(dir / "pc.mrk.json"));
}

namespace {

PlacedMask voxelisedMesh(const TriMesh& m, double spacing) {
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  PlacedMask g = gridCovering({lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]}, spacing, 4.0);
  voxeliseSurface(toPolyData(m), g);
  return g;
}

/// Writes `labels` (values 1..names.size()) as a .seg.nrrd with one segment per name.
void writeLabels(const Mask& labels, const ImageGeometry& g, const std::vector<std::string>& names, const fs::path& p) {
  std::vector<Segment> segs;
  for (size_t k = 0; k < names.size(); ++k) {
    Segment s;
    s.id = names[k];
    s.name = names[k];
    s.labelValue = int(k + 1);
    segs.push_back(s);
  }
  auto node = vtkSmartPointer<SegmentationNode>::Take(SegmentationNode::New());
  node->setContent({imageFromMask(labels)}, segs, g);
  io::writeSegmentation(*node, p.string());
}

/// The source liver's label and the target's four segments (split by planes
/// in the shape's frame; the target of rotatedCopyCase is R * source).
void segmentCase(const fs::path& dir) {
  const TriMesh source = test::ellipsoid(12, 80, 60, 45);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  TriMesh target = source;
  for (Eigen::Index i = 0; i < target.V.rows(); ++i) target.V.row(i) = (R * source.V.row(i).transpose()).transpose();
  const PlacedMask liver = voxelisedMesh(source, 2.0);
  writeLabels(liver.mask, liver.geometry, {"liver"}, dir / "source-liver.seg.nrrd");
  PlacedMask t = voxelisedMesh(target, 2.0);
  for (int z = 0; z < t.mask.nz; ++z)
    for (int y = 0; y < t.mask.ny; ++y)
      for (int x = 0; x < t.mask.nx; ++x)
        if (t.mask.at(x, y, z)) {
          const Vec3 p = t.position(x, y, z);
          const Eigen::Vector3d q = R.transpose() * Eigen::Vector3d(p[0], p[1], p[2]);
          t.mask.at(x, y, z) = uint8_t(1 + (q[0] > 15.3) + 2 * (q[2] > -5.5));
        }
  writeLabels(t.mask, t.geometry, {"Q1", "Q2", "Q3", "Q4"}, dir / "target-segments.seg.nrrd");
}

} // namespace

TEST(ProjectCli, SegmentsOfARotatedCopyLandOnTheOriginal) {
  const fs::path dir = test::tempDir("cli-project-segments");
  const std::string base = rotatedCopyCase(dir).first;
  segmentCase(dir);
  const std::string segments = " --quiet --target-segments " + (dir / "target-segments.seg.nrrd").string() +
                               " --source-label " + (dir / "source-liver.seg.nrrd").string() + " --output-segments " +
                               (dir / "out.seg.nrrd").string();
  // Segments and curves in one run, through a reference.
  const auto r = cli(base + segments + referenceCase(dir) + " --json " + (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("projected 4 segments through the reference"), std::string::npos) << r.out;
  std::ifstream in(dir / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["segments"].size(), 4u) << j.dump();
  double sum = 0;
  for (const auto& s : j["segments"]) {
    EXPECT_NEAR(s["volume_ml"].get<double>(), s["target_volume_ml"].get<double>(), 0.03 * s["target_volume_ml"].get<double>())
        << s.dump();
    sum += s["volume_ml"].get<double>();
  }
  EXPECT_NEAR(sum, j["source_liver_ml"].get<double>(), 1e-6);
  EXPECT_EQ(j["segment_transfer"]["method"], "harmonic");
  const auto out = io::readSegmentation((dir / "out.seg.nrrd").string());
  ASSERT_EQ(out->segments().size(), 4u);
  EXPECT_EQ(out->segments()[2].name, "Q3");
  EXPECT_NEAR(out->volumeML(out->segments()[2].id), j["segments"][2]["volume_ml"].get<double>(), 1e-6);
  EXPECT_TRUE(fs::exists(dir / "pc.mrk.json"));
  // Segments only (no curves), directly.
  const std::string onlySegments = "project --source " + (dir / "source.vtk").string() + " --source-landmarks " +
                                   (dir / "sl.mrk.json").string() + " --target " + (dir / "target.vtk").string() +
                                   " --target-landmarks " + (dir / "tl.mrk.json").string();
  fs::remove(dir / "out.seg.nrrd");
  const auto direct = cli(onlySegments + segments);
  ASSERT_EQ(direct.code, 0) << direct.err;
  EXPECT_TRUE(fs::exists(dir / "out.seg.nrrd"));
}

TEST(ProjectCli, SegmentRefusals) {
  const fs::path dir = test::tempDir("cli-project-segments-bad");
  const std::string base = rotatedCopyCase(dir).first + " --quiet";
  segmentCase(dir);
  auto bad = cli(base + " --target-segments " + (dir / "target-segments.seg.nrrd").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("needs --source-label and --output-segments"), std::string::npos) << bad.err;
  // The source label 200 mm away from the source surface: a different frame.
  auto moved = io::readSegmentation((dir / "source-liver.seg.nrrd").string());
  ImageGeometry g = moved->geometry();
  g.origin[0] += 200;
  moved->setGeometry(g);
  io::writeSegmentation(*moved, (dir / "moved.seg.nrrd").string());
  bad = cli(base + " --target-segments " + (dir / "target-segments.seg.nrrd").string() + " --source-label " +
            (dir / "moved.seg.nrrd").string() + " --output-segments " + (dir / "out.seg.nrrd").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("same frame"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "out.seg.nrrd"));
  EXPECT_FALSE(fs::exists(dir / "pc.mrk.json")); // nothing written after a refusal
  bad = cli("project --source a.vtk --source-landmarks b --target c.vtk --target-landmarks d");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("nothing to project"), std::string::npos) << bad.err;
}

TEST(ProjectCli, ShapeRefinedProjectionOfARotatedCopyLandsOnTheOriginal) {
  const fs::path dir = test::tempDir("cli-project-shape");
  const auto [base, lhvPoints] = rotatedCopyCase(dir);
  const auto r = cli(base + " --refine-shape --quiet --source-curves " + (dir / "sc.mrk.json").string() + " --json " +
                     (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("shape_refinement")) << j.dump();
  // A rigid copy has the same features where FLASH already put them: the refinement has nothing to move.
  EXPECT_LT(j["shape_refinement"]["mean_sphere_displacement_deg"].get<double>(), 0.5);
  for (const char* name : {"LHV", "RHV"}) EXPECT_LT(j["curves"][name]["mean"].get<double>(), 0.5) << name;
  EXPECT_EQ(io::readMarkups((dir / "pc.mrk.json").string())[0]->pointCount(), int(lhvPoints));
}

TEST(ProjectCli, NotchAnchoredCurveEndsOnTheSourcesProposedNotch) {
  const fs::path dir = test::tempDir("cli-project-notch");
  const auto [base, lhvPoints] = rotatedCopyCase(dir);
  (void)lhvPoints;
  // LHV stands in for a ligament: the end nearer the target's proposed notch goes onto the source's proposed notch.
  // The livers as the CLI reads them (the file's precision).
  const LigamentEnds source = proposedLigamentEnds(fromPolyData(io::readModel((dir / "source.vtk").string())->polyData()));
  const LigamentEnds targetEnds = proposedLigamentEnds(fromPolyData(io::readModel((dir / "target.vtk").string())->polyData()));
  const auto lhv = io::readMarkups((dir / "tc.mrk.json").string())[0];
  const bool lastAtNotch = distance(lhv->points().back().position, targetEnds.notch) <=
                           distance(lhv->points().front().position, targetEnds.notch);
  auto notchEnd = [&](const fs::path& file) {
    const auto out = io::readMarkups(file.string());
    return lastAtNotch ? out[0]->points().back().position : out[0]->points().front().position;
  };
  ASSERT_EQ(cli(base + " --quiet").code, 0);
  ASSERT_GT(distance(notchEnd(dir / "pc.mrk.json"), source.notch), 1.0) << "the test needs a projected end off the notch";
  const auto r = cli(base + " --quiet --anchor-notch LHV --json " + (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(distance(notchEnd(dir / "pc.mrk.json"), source.notch), 1e-3);
  std::ifstream in(dir / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["notch_anchor"]["anchored"], nlohmann::json::array({"LHV"})) << j.dump();
  EXPECT_EQ(j["notch_anchor"]["superior_end"], false);
  ASSERT_EQ(cli(base + " --quiet --anchor-notch LHV --anchor-superior").code, 0);
  const auto out = io::readMarkups((dir / "pc.mrk.json").string());
  EXPECT_LT(distance(lastAtNotch ? out[0]->points().front().position : out[0]->points().back().position, source.superior),
            1e-3);
  auto bad = cli(base + " --quiet --anchor-notch Ligament");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("'Ligament'"), std::string::npos) << bad.err;
  bad = cli(base + " --quiet --anchor-superior");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--anchor-notch"), std::string::npos) << bad.err;
}
