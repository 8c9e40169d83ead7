// hepatica-cli segment through the real executable: a phantom segmented
// from its seed file and from --seed options, the report (timings, peak
// memory, parameters), the surface, presets and parameter files, bad input.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>
#include "cli/CliRunner.h"

namespace fs = std::filesystem;

using hepatica::test::CliRun;
using hepatica::test::cli;
using hepatica::test::slurp;

namespace {
fs::path workDir() {
  static const fs::path dir = ::hepatica::test::tempDir("segment-cli");
  return dir;
}

std::string path(const std::string& name) { return (workDir() / name).string(); }

// One phantom for the whole suite (the default 384x384x120 grid).
class SegmentCli : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    const CliRun r = cli("phantom --quiet --noise 15 --output-ct " + path("ct.nrrd") + " --output-label " +
                         path("ref.seg.nrrd") + " --seeds-out " + path("seeds.mrk.json"));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static std::string ct() { return " --ct " + path("ct.nrrd"); }
  static std::string seeds() { return " --seeds " + path("seeds.mrk.json"); }
};

double voeOf(const std::string& seg) {
  const CliRun e = cli("evaluate --reference " + path("ref.seg.nrrd") + " --segmentation " + seg + " --json " +
                       path("metrics.json"));
  EXPECT_EQ(e.code, 0) << e.err;
  return nlohmann::json::parse(slurp(path("metrics.json"))).at("VOE").get<double>();
}
} // namespace

TEST_F(SegmentCli, SegmentsThePhantomAndWritesReportAndSurface) {
  const CliRun r = cli("segment" + ct() + seeds() + " --output " + path("liver.seg.nrrd") + " --surface " +
                       path("liver.vtp") + " --report " + path("report.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("segment:"), std::string::npos);  // progress on stderr
  EXPECT_TRUE(fs::exists(path("liver.vtp")));
  EXPECT_GT(fs::file_size(path("liver.vtp")), 1000u);
  const auto rep = nlohmann::json::parse(slurp(path("report.json")));
  EXPECT_GT(rep.at("peakMemoryMB").get<double>(), 10.0);
  EXPECT_EQ(rep.at("preset"), "best");
  EXPECT_TRUE(rep.at("parameters").contains("graphCut"));
  std::vector<std::string> stages;
  for (const auto& t : rep.at("timings")) stages.push_back(t.at("stage"));
  EXPECT_EQ(stages.front(), "read");
  EXPECT_EQ(stages.back(), "write");
  EXPECT_NE(std::find(stages.begin(), stages.end(), "graph cut"), stages.end());
  EXPECT_LT(voeOf(path("liver.seg.nrrd")), 15.0);
}

TEST_F(SegmentCli, SeedsOnTheCommandLineAndAPlainLabelmap) {
  // The seed file's points (right and left lobe), given as --seed options.
  const auto j = nlohmann::json::parse(slurp(path("seeds.mrk.json")));
  std::string args;
  for (const auto& cp : j.at("markups").at(0).at("controlPoints")) {
    const auto& p = cp.at("position");
    std::ostringstream s;
    s.precision(10);
    s << " --seed " << p[0].get<double>() << "," << p[1].get<double>() << "," << p[2].get<double>();
    args += s.str();
  }
  const CliRun r = cli("segment --quiet" + ct() + args + " --output " + path("liver.nii.gz"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet
  EXPECT_LT(voeOf(path("liver.nii.gz")), 15.0);
}

TEST_F(SegmentCli, ParameterFileAndPaperPreset) {
  std::ofstream(path("params.json")) << R"({"mrl": {"iterations": 3}, "computeSurface": false})";
  const CliRun r = cli("segment --quiet --preset paper" + ct() + seeds() + " --params " + path("params.json") +
                       " --output " + path("paper.seg.nrrd") + " --report " + path("paper.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(slurp(path("paper.json")));
  EXPECT_EQ(rep.at("parameters").at("mrl").at("iterations"), 3);
  EXPECT_EQ(rep.at("parameters").at("postProcessing").at("bottleneckRatio"), 0.6);  // the paper's T_b
}

TEST_F(SegmentCli, BadInputExitsWithCode2AndAMessage) {
  const std::string out = " --output " + path("bad.seg.nrrd");
  struct Case {
    std::string args, message;
  } cases[] = {
      {ct() + out, "no seeds"},
      {ct() + " --seed 9999,9999,9999" + out, "outside the volume"},
      {ct() + " --seed 1,2" + out, "three"},
      {ct() + seeds() + " --preset fancy" + out, "--preset"},
      {" --ct " + path("missing.nrrd") + seeds() + out, "missing.nrrd"},
  };
  for (const auto& c : cases) {
    const CliRun r = cli("segment" + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  std::ofstream(path("typo.json")) << R"({"graphCut": {"alpah": 0.5}})";
  const CliRun r = cli("segment" + ct() + seeds() + " --params " + path("typo.json") + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("alpah"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("bad.seg.nrrd")));
}
