// hepatica-cli through its real executable: exit codes, messages, outputs.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "TestData.h"
#include "io/MarkupsIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/MarkupsNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "cli/CliRunner.h"

namespace fs = std::filesystem;
using namespace hepatica;

using hepatica::test::CliRun;
using hepatica::test::cli;
using hepatica::test::slurp;

TEST(Cli, HelpForEverySubcommand) {
  for (const char* sub : {"info", "convert", "phantom", "demo"}) {
    CliRun r = cli(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << ": " << r.out;
  }
}

TEST(Cli, UnknownSubcommandOrMissingArgumentIsBadInput) {
  EXPECT_EQ(cli("frobnicate").code, 2);
  EXPECT_EQ(cli("info").code, 2);
  EXPECT_EQ(cli("phantom --size 0,10,10 --output-ct /tmp/x.nrrd --output-label /tmp/y.nrrd").code, 2);
}

TEST(Cli, MissingFileNamesTheFile) {
  CliRun r = cli("info /nonexistent/ct.nii.gz");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/ct.nii.gz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
}

TEST(Cli, CorruptFileIsBadInputNotACrash) {
  fs::path dir = test::tempDir("cli-corrupt");
  std::ofstream(dir / "broken.nii.gz") << "this is not a nifti file";
  std::ofstream(dir / "broken.stl") << "solid x\nfacet normal nan\n";
  for (const char* f : {"broken.nii.gz", "broken.stl"}) {
    CliRun r = cli("info " + (dir / f).string());
    EXPECT_EQ(r.code, 2) << f << ": " << r.err;
    EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
  }
}

// The phantom's venous trees written apart, for planning on the demo case:
// both non-empty, inside the liver but for their roots, and not the same voxels.
TEST(Cli, PhantomWritesItsPortalAndHepaticVeins) {
  fs::path dir = test::tempDir("cli-phantom-vessels");
  const std::string ct = (dir / "ct.nrrd").string(), label = (dir / "liver.seg.nrrd").string();
  const std::string pv = (dir / "pv.seg.nrrd").string(), hv = (dir / "hv.seg.nrrd").string();
  CliRun r = cli("phantom --quiet --output-ct " + ct + " --output-label " + label + " --size 256,192,64 --spacing 0.8,0.8,2.0 " +
                 "--output-portal-veins " + pv + " --output-hepatic-veins " + hv);
  ASSERT_EQ(r.code, 0) << r.err;
  auto liver = io::readSegmentation(label), portal = io::readSegmentation(pv), hepatic = io::readSegmentation(hv);
  ASSERT_EQ(portal->segments().size(), 1u);
  EXPECT_EQ(portal->segments().front().name, "Portal veins");
  EXPECT_EQ(hepatic->segments().front().name, "Hepatic veins");
  auto voxels = [](const SegmentationNode& s) { return static_cast<const uint8_t*>(s.layer(0)->GetScalarPointer()); };
  const size_t n = size_t(256) * 192 * 64;
  size_t p = 0, h = 0, pInside = 0, hInside = 0, both = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool inLiver = voxels(*liver)[i] != 0, inP = voxels(*portal)[i] != 0, inH = voxels(*hepatic)[i] != 0;
    p += inP, h += inH, pInside += inP && inLiver, hInside += inH && inLiver, both += inP && inH;
  }
  EXPECT_GT(p, 1000u);
  EXPECT_GT(h, 1000u);
  EXPECT_GT(double(pInside), 0.5 * double(p)) << "the portal tree lies in the liver but for its trunk";
  EXPECT_GT(double(hInside), 0.5 * double(h)) << "the hepatic veins lie in the liver but for their roots";
  // The grown trees cross in places (5 % of the smaller one on this grid), they are not one tree twice.
  EXPECT_LT(double(both), 0.1 * double(std::min(p, h)));
}

TEST(Cli, PhantomThenInfoAndConvert) {
  fs::path dir = test::tempDir("cli-phantom");
  const std::string ct = (dir / "ct.nrrd").string(), label = (dir / "liver.seg.nrrd").string();
  const std::string seeds = (dir / "seeds.mrk.json").string();
  CliRun r = cli("phantom --output-ct " + ct + " --output-label " + label + " --size 256,192,48 --spacing 0.8,0.8,3.0 "
              "--seed 3 --seeds-out " + seeds);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("%"), std::string::npos) << "progress on stderr expected: " << r.err;

  auto volume = io::readVolume(ct);
  int dims[3];
  volume->imageData()->GetDimensions(dims);
  EXPECT_EQ(dims[0], 256);
  EXPECT_EQ(dims[1], 192);
  EXPECT_EQ(dims[2], 48);
  EXPECT_NEAR(volume->geometry().spacing[2], 3.0, 1e-9);
  auto seg = io::readSegmentation(label);
  ASSERT_FALSE(seg->segments().empty());
  EXPECT_GT(seg->voxelCount(seg->segments().front().id), 1000u);
  auto markups = io::readMarkups(seeds);
  ASSERT_EQ(markups.size(), 1u);
  EXPECT_EQ(markups.front()->pointCount(), 2);

  CliRun info = cli("info --json " + ct);
  ASSERT_EQ(info.code, 0) << info.err;
  auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["kind"], "volume");
  EXPECT_EQ(j["dimensions"][1], 192);
  EXPECT_EQ(j["scalarType"], "short");

  const std::string nii = (dir / "ct.nii.gz").string();
  ASSERT_EQ(cli("convert " + ct + " " + nii).code, 0);
  auto converted = io::readVolume(nii);
  EXPECT_TRUE(converted->geometry().approxEquals(volume->geometry(), 1e-4));

  // Refuses to overwrite its own input, and to convert across kinds.
  CliRun same = cli("convert " + ct + " " + ct);
  EXPECT_EQ(same.code, 2);
  EXPECT_EQ(cli("convert " + ct + " " + (dir / "x.stl").string()).code, 2);
}

TEST(Cli, DemoWritesResultsAndReport) {
  fs::path dir = test::tempDir("cli-demo");
  CliRun r = cli("demo --output " + dir.string() + " --size 96,96,40");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir / "report.json"));
  auto report = nlohmann::json::parse(slurp(dir / "report.json"));
  EXPECT_GT(report["phantom"]["liver_volume_ml"].get<double>(), 50.0);
  EXPECT_TRUE(fs::exists(dir / "ct.nrrd"));
  EXPECT_TRUE(fs::exists(dir / "liver.seg.nrrd"));
  EXPECT_TRUE(fs::exists(dir / "liver-surface.vtp"));
  EXPECT_TRUE(fs::exists(dir / "scene" / "scene.json"));
  EXPECT_TRUE(report["surface"]["closed"].get<bool>());
}
