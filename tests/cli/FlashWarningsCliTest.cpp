// hepatica-cli register where the landmarks cannot all be met without
// folding (two labels swapped on the target): it maps anyway, fold-free, and
// says which landmarks it did not meet, on stderr and in the report.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "TestData.h"
#include "cli/CliInputFiles.h"
#include "cli/CliRunner.h"
#include "core/mapping/MappingTestMeshes.h"
#include "mapping/MappingPipeline.h"

namespace fs = std::filesystem;
using namespace hepatica;

TEST(FlashWarningsCliTest, RegisterWithSwappedLabelsReturnsAFoldFreeMapAndNamesTheUnmetLandmarks) {
  const fs::path dir = test::tempDir("register-cli-swapped");
  const TriMesh liver = test::liverLike(10);
  const std::vector<int> ids = test::axisExtremes(liver);
  Matrix3Xr points(Eigen::Index(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) points.row(Eigen::Index(i)) = liver.V.row(ids[i]);
  const std::vector<std::string> labels = {"1", "2", "3", "4", "5", "6"}, swapped = {"3", "2", "1", "4", "5", "6"};
  writeLandmarkFile((dir / "s.mrk.json").string(), "landmarks", labels, points);
  writeLandmarkFile((dir / "t.mrk.json").string(), "landmarks", swapped, points);
  const std::string mesh = test::writeMeshFile(liver, dir / "liver.vtp");
  const test::CliRun r = test::cli("register --quiet --source " + mesh + " --source-landmarks " + (dir / "s.mrk.json").string() +
                                   " --target " + mesh + " --target-landmarks " + (dir / "t.mrk.json").string() +
                                   " --output-dir " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("register: warning: landmarks not met"), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(test::slurp(dir / "out" / "report.json"));
  EXPECT_EQ(report["flipped_triangles"], 0);
  EXPECT_TRUE(report["closest_fold_free"].get<bool>());
  ASSERT_FALSE(report["unmet_landmarks"].empty()) << report.dump();
  bool swappedNamed = false;
  for (const auto& u : report["unmet_landmarks"]) {
    EXPECT_GT(u["mean_edges"].get<double>(), 0.01);
    swappedNamed |= u["label"] == "1" || u["label"] == "3";
  }
  EXPECT_TRUE(swappedNamed) << report["unmet_landmarks"].dump();
  // The path to it: a closest-map step, and the landmarks left out are among those not met.
  const std::string repair = report["flash_repair"].get<std::string>();
  EXPECT_TRUE(repair == "closest flow" || repair == "aligned conformal map" || repair.rfind("leave-out, then ", 0) == 0) << repair;
  EXPECT_EQ(repair.rfind("leave-out", 0) == 0, !report["left_out_landmarks"].empty()) << report.dump();
  for (const auto& out : report["left_out_landmarks"]) {
    bool unmet = false;
    for (const auto& u : report["unmet_landmarks"]) unmet |= u["label"] == out;
    EXPECT_TRUE(unmet) << out << " left out but not listed as unmet";
  }
  EXPECT_GT(report["landmark_mismatch_after"].get<double>(), 0.0);
  bool warned = false;
  for (const auto& w : report["warnings"]) warned |= w.get<std::string>().find("do not lie in the same order") != std::string::npos;
  EXPECT_TRUE(warned) << report["warnings"].dump();
  EXPECT_TRUE(fs::exists(dir / "out" / "registered_source.vtp"));
}
