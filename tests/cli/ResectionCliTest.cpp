// hepatica-cli resection on a synthetic liver written as labelmaps: the
// output files, the JSON report, and the bad-input exit codes.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CliRunner.h"
#include "TestData.h"
#include "core/resection/SyntheticLiver.h"
#include "io/MarkupsIO.h"
#include "io/SegmentationIO.h"
#include "scene/MarkupsNode.h"
#include "scene/SegmentationNode.h"

using namespace hepatica;
using hepatica::test::cli;
namespace fs = std::filesystem;

namespace {

std::string writeMask(const Mask& m, const ImageGeometry& g, const fs::path& path) {
  auto node = vtkSmartPointer<SegmentationNode>::Take(SegmentationNode::New());
  const int dims[3] = {m.nx, m.ny, m.nz};
  node->setGrid(dims, g);
  const std::string id = node->addSegment("mask", {1, 0, 0});
  node->setSegmentMask(id, imageFromMask(m));
  io::writeSegmentation(*node, path.string());
  return path.string();
}

struct Files {
  fs::path dir;
  std::string liver, portal, hepatic, twoVeins, outside;
};

const Files& files() {
  static const Files f = [] {
    Files out;
    out.dir = test::tempDir("cli-resection");
    const test::SyntheticLiver s = test::makeSyntheticLiver(2.5);
    out.liver = writeMask(s.liver.mask, s.liver.geometry, out.dir / "liver.seg.nrrd");
    out.portal = writeMask(s.portal, s.liver.geometry, out.dir / "portal.seg.nrrd");
    out.hepatic = writeMask(s.hepatic, s.liver.geometry, out.dir / "hepatic.seg.nrrd");
    Mask far;
    test::rasterise({{{-95, -60, -80}, {95, -60, -80}, 3.0}}, s.liver, far);
    out.outside = writeMask(far, s.liver.geometry, out.dir / "outside.seg.nrrd");
    Mask two;
    test::rasterise({s.hepaticTubes[0], s.hepaticTubes[1], s.hepaticTubes[2]}, s.liver, two); // IVC, RHV, MHV
    out.twoVeins = writeMask(two, s.liver.geometry, out.dir / "two-veins.seg.nrrd");
    return out;
  }();
  return f;
}

std::string args(const std::string& liver, const std::string& portal, const std::string& hepatic, const fs::path& out) {
  return "resection --liver " + liver + " --portal-veins " + portal + " --hepatic-veins " + hepatic + " --output-dir " +
         out.string();
}

} // namespace

TEST(ResectionCli, WritesPathsSegmentsAndTheReport) {
  const Files& f = files();
  const fs::path out = f.dir / "plan", report = f.dir / "plan.json";
  const auto r = cli(args(f.liver, f.portal, f.hepatic, out) + " --json " + report.string() +
                     " --remove-segments II,III");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("resection:"), std::string::npos) << "progress goes to stderr";
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["segments"].size(), 8u);
  const char* names[] = {"I", "II", "III", "IV", "V", "VI", "VII", "VIII"};
  double sum = 0;
  for (int s = 0; s < 8; ++s) {
    EXPECT_EQ(j["segments"][s]["name"], names[s]);
    EXPECT_GT(j["segments"][s]["volume_ml"].get<double>(), 0);
    sum += j["segments"][s]["volume_ml"].get<double>();
  }
  EXPECT_NEAR(sum, j["liver_volume_ml"].get<double>(), 1e-6);
  EXPECT_EQ(j["paths"], nlohmann::json::parse(R"(["LHV","MHV","RHV","LPV","RPV"])"));
  for (const std::string name : {"LHV", "MHV", "RHV", "LPV", "RPV"}) {
    const auto nodes = io::readMarkups((out / (name + ".mrk.json")).string());
    ASSERT_EQ(nodes.size(), 1u);
    EXPECT_EQ(nodes[0]->name(), name);
    EXPECT_GT(nodes[0]->pointCount(), 5);
  }
  const auto seg = io::readSegmentation((out / "segments.seg.nrrd").string());
  ASSERT_EQ(seg->segments().size(), 8u);
  EXPECT_EQ(seg->segments()[3].name, "IV");
  EXPECT_NEAR(seg->volumeML(seg->segments()[3].id), j["segments"][3]["volume_ml"].get<double>(), 1e-6);
  const auto& v = j["virtual_resection"];
  EXPECT_NEAR(v["resected_ml"].get<double>(),
              j["segments"][1]["volume_ml"].get<double>() + j["segments"][2]["volume_ml"].get<double>(), 1e-6);
  EXPECT_NEAR(v["flrv_percent"].get<double>(), 100 * v["flrv_ml"].get<double>() / j["liver_volume_ml"].get<double>(), 1e-6);
  ASSERT_EQ(v["segments_split"].size(), 8u);
  EXPECT_NEAR(v["segments_split"][1]["resected_ml"].get<double>(), j["segments"][1]["volume_ml"].get<double>(), 1e-6);
  EXPECT_NEAR(v["segments_split"][3]["remnant_ml"].get<double>(), j["segments"][3]["volume_ml"].get<double>(), 1e-6);
  // The synthetic LPV divides at once (no umbilical portion): the LHV decides, said in the report.
  EXPECT_EQ(j["left_boundary"], "left hepatic vein");
  EXPECT_TRUE(j["umbilical_plane"].is_null());
  bool warned = false;
  for (const auto& w : j["warnings"]) warned |= w.get<std::string>().find("umbilical portion") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(ResectionCli, BadInputExitsWithTwoAndAReason) {
  const Files& f = files();
  const fs::path out = f.dir / "bad";
  auto r = cli(args(f.liver, f.outside, f.hepatic, out));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("outside the liver"), std::string::npos) << r.err;
  r = cli(args(f.liver, f.portal, (f.dir / "missing.seg.nrrd").string(), out));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.seg.nrrd"), std::string::npos) << r.err;
  r = cli(args(f.liver, f.portal, f.twoVeins, out)); // no left hepatic vein
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing branches"), std::string::npos) << r.err;
  r = cli(args(f.liver, f.portal, f.hepatic, out) + " --method curved");
  EXPECT_EQ(r.code, 2);
  r = cli(args(f.liver, f.portal, f.hepatic, out) + " --left-boundary falciform");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--left-boundary"), std::string::npos) << r.err;
  r = cli(args(f.liver, f.portal, f.hepatic, out) + " --remove-segments IX");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("IX"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "segments.seg.nrrd")) << "nothing is written after a refusal";
}

TEST(ResectionCli, SksurgeryPatientMeshes) {
  HEPATICA_REQUIRE_SHARED(dir, "sksurgery-liver/patient_liver_models");
  const fs::path out = files().dir / "patient", report = files().dir / "patient.json";
  const auto r = cli("resection --liver " + (dir / "liver.vtk").string() + " --portal-veins " +
                     (dir / "portal_vein.vtk").string() + " --hepatic-veins " + (dir / "hepatic_veins.vtk").string() +
                     " --output-dir " + out.string() + " --json " + report.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["liver_volume_ml"].get<double>(), 2316, 50);
  EXPECT_EQ(j["paths"].size(), 5u);
  std::printf("%s\n", j["segments"].dump().c_str());
}
