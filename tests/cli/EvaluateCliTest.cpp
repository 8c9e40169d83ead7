// hepatica-cli evaluate through the real executable: metrics of known
// cases, label selection, JSON and CSV outputs, batch mode, bad input.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sys/wait.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include "TestData.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "cli/CliRunner.h"

namespace fs = std::filesystem;
using namespace hepatica;

using hepatica::test::CliRun;
using hepatica::test::cli;
using hepatica::test::slurp;

namespace {
using Dims = std::array<int, 3>;

/// A labelmap: boxes of labels on a grid with spacing 0.5 x 1.25 x 2 mm.
struct Labelmap {
  Dims dims{16, 14, 14};
  Vec3 spacing{0.5, 1.25, 2.0};
  std::vector<std::uint8_t> values = std::vector<std::uint8_t>(16 * 14 * 14, 0);

  Labelmap& box(const Dims& lo, const Dims& size, std::uint8_t label) {
    for (int k = lo[2]; k < lo[2] + size[2]; ++k)
      for (int j = lo[1]; j < lo[1] + size[1]; ++j)
        for (int i = lo[0]; i < lo[0] + size[0]; ++i) values[(size_t(k) * dims[1] + j) * dims[0] + i] = label;
    return *this;
  }

  vtkSmartPointer<vtkImageData> image() const {
    auto img = vtkSmartPointer<vtkImageData>::New();
    img->SetDimensions(dims.data());
    img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    std::copy(values.begin(), values.end(), static_cast<std::uint8_t*>(img->GetScalarPointer()));
    return img;
  }

  ImageGeometry geometry() const {
    ImageGeometry g;
    g.spacing = spacing;
    g.origin = {-10, 20, -300};
    return g;
  }

  std::string write(const fs::path& path) const {
    vtkNew<VolumeNode> v;
    v->setImageData(image(), geometry());
    io::writeVolume(*v, path.string());
    return path.string();
  }

  std::string writeSegmentation(const fs::path& path) const {
    vtkNew<SegmentationNode> s;
    s->setGrid(dims.data(), geometry());
    const std::string id = s->addSegment("liver", {0.8, 0.4, 0.3});
    s->setSegmentMask(id, image());
    io::writeSegmentation(*s, path.string());
    return path.string();
  }
};

// The hand-computed shifted cube of SegmentationMetricsTest: n = 10, k = 2 along i.
constexpr double kCubeVOE = 100.0 / 3.0, kCubeASD = 364.0 / 976.0;
const double kCubeRMSD = std::sqrt(346.0 / 976.0);

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}
} // namespace

TEST(EvaluateCli, Help) {
  CliRun r = cli("evaluate --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--reference"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--batch"), std::string::npos) << r.out;
}

TEST(EvaluateCli, ShiftedCubeMetricsAndJson) {
  fs::path dir = test::tempDir("evaluate-cube");
  const std::string ref = Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "ref.nii.gz");
  const std::string seg = Labelmap().box({4, 2, 2}, {10, 10, 10}, 1).write(dir / "seg.nrrd");
  CliRun r = cli("evaluate --quiet --reference " + ref + " --segmentation " + seg + " --json " + (dir / "m.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* key : {"VOE", "RVD", "ASD", "RMSD", "MSD", "total"}) EXPECT_NE(r.out.find(key), std::string::npos) << r.out;
  const auto j = readJson(dir / "m.json");
  EXPECT_NEAR(j["VOE"].get<double>(), kCubeVOE, 1e-9);
  EXPECT_NEAR(j["RVD"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["ASD"].get<double>(), kCubeASD, 1e-9);
  EXPECT_NEAR(j["RMSD"].get<double>(), kCubeRMSD, 1e-9);
  EXPECT_NEAR(j["MSD"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["scores"]["ASD"].get<double>(), 100.0 - 25.0 * kCubeASD, 1e-9);
  EXPECT_DOUBLE_EQ(j["scores"]["VOE"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["scores"]["RVD"].get<double>(), 100.0);
  const double total = (0.0 + 100.0 + (100 - 25 * kCubeASD) + (100 - 25 * kCubeRMSD / 1.8) + (100 - 25 * 1.0 / 19)) / 5;
  EXPECT_NEAR(j["scores"]["total"].get<double>(), total, 1e-9);
}

TEST(EvaluateCli, JsonToStdoutAndSegNrrdInput) {
  fs::path dir = test::tempDir("evaluate-stdout");
  const std::string ref = Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "ref.mha");
  const std::string seg = Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).writeSegmentation(dir / "seg.seg.nrrd");
  CliRun r = cli("evaluate --quiet --reference " + ref + " --segmentation " + seg + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["VOE"].get<double>(), 0.0);
  EXPECT_EQ(j["scores"]["total"].get<double>(), 100.0);
}

TEST(EvaluateCli, LabelSelection) {
  fs::path dir = test::tempDir("evaluate-labels");
  // Reference: label 5 = the cube, label 2 = another box; segmentation: label 3 = the shifted cube.
  const std::string ref =
      Labelmap().box({2, 2, 2}, {10, 10, 10}, 5).box({13, 0, 0}, {3, 3, 3}, 2).write(dir / "ref.nii.gz");
  const std::string seg = Labelmap().box({4, 2, 2}, {10, 10, 10}, 3).box({0, 12, 12}, {2, 2, 2}, 1).write(dir / "seg.nii.gz");
  CliRun r = cli("evaluate --quiet --reference " + ref + " --reference-label 5 --segmentation " + seg +
              " --segmentation-label 3 --json " + (dir / "m.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(readJson(dir / "m.json")["ASD"].get<double>(), kCubeASD, 1e-9);

  CliRun any = cli("evaluate --quiet --reference " + ref + " --segmentation " + seg + " --json " + (dir / "any.json").string());
  ASSERT_EQ(any.code, 0) << any.err;
  EXPECT_GT(readJson(dir / "any.json")["VOE"].get<double>(), kCubeVOE);  // nonzero = both labels

  CliRun missing = cli("evaluate --quiet --reference " + ref + " --reference-label 7 --segmentation " + seg);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("label 7"), std::string::npos) << missing.err;
}

TEST(EvaluateCli, MismatchedGridsAreBadInput) {
  fs::path dir = test::tempDir("evaluate-grids");
  Labelmap other;
  other.dims = {16, 14, 15};
  other.values.assign(16 * 14 * 15, 0);
  const std::string ref = Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "ref.nii.gz");
  const std::string seg = other.box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "seg.nii.gz");
  CliRun r = cli("evaluate --quiet --reference " + ref + " --segmentation " + seg);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("16x14x14"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("16x14x15"), std::string::npos) << r.err;
}

TEST(EvaluateCli, EmptyMasks) {
  fs::path dir = test::tempDir("evaluate-empty");
  const std::string ref = Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "ref.nii.gz");
  const std::string empty = Labelmap().write(dir / "empty.nii.gz");
  CliRun r = cli("evaluate --quiet --reference " + ref + " --segmentation " + empty + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["VOE"].get<double>(), 100.0);
  EXPECT_EQ(j["RVD"].get<double>(), -100.0);
  EXPECT_TRUE(j["ASD"].is_null());  // +inf: JSON has no infinity
  EXPECT_EQ(j["scores"]["total"].get<double>(), 0.0);
  CliRun human = cli("evaluate --quiet --reference " + ref + " --segmentation " + empty);
  EXPECT_NE(human.out.find("inf"), std::string::npos) << human.out;
  CliRun both = cli("evaluate --quiet --reference " + empty + " --segmentation " + empty);
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("empty"), std::string::npos) << both.err;
}

TEST(EvaluateCli, BadArguments) {
  EXPECT_EQ(cli("evaluate").code, 2);
  EXPECT_EQ(cli("evaluate --reference /tmp/a.nii.gz").code, 2);
  EXPECT_EQ(cli("evaluate --batch /tmp/c.csv --reference /tmp/a.nii.gz").code, 2);
  CliRun r = cli("evaluate --reference /nonexistent/ref.nii.gz --segmentation /nonexistent/seg.nii.gz");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/ref.nii.gz"), std::string::npos) << r.err;
}

TEST(EvaluateCli, BatchWritesTableAndJsonWithMeanAndSd) {
  fs::path dir = test::tempDir("evaluate-batch");
  fs::create_directories(dir / "cases");
  Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "cases" / "ref.nii.gz");
  Labelmap().box({4, 2, 2}, {10, 10, 10}, 1).write(dir / "cases" / "shifted.nii.gz");
  Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "cases" / "same.nii.gz");
  std::ofstream(dir / "cases.csv") << "reference,segmentation,name\n"
                                   << "cases/ref.nii.gz,cases/shifted.nii.gz,shifted\n"
                                   << "cases/ref.nii.gz,cases/same.nii.gz,\"same, exactly\"\n";
  CliRun r = cli("evaluate --quiet --batch " + (dir / "cases.csv").string() + " --table " + (dir / "t.csv").string() +
              " --json " + (dir / "b.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("shifted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mean"), std::string::npos) << r.out;

  const auto j = readJson(dir / "b.json");
  ASSERT_EQ(j["cases"].size(), 2u);
  EXPECT_EQ(j["cases"][0]["name"], "shifted");
  EXPECT_EQ(j["cases"][1]["name"], "same, exactly");
  EXPECT_NEAR(j["cases"][0]["ASD"].get<double>(), kCubeASD, 1e-9);
  EXPECT_EQ(j["summary"]["count"], 2);
  EXPECT_NEAR(j["summary"]["mean"]["VOE"].get<double>(), kCubeVOE / 2, 1e-9);
  EXPECT_NEAR(j["summary"]["sd"]["VOE"].get<double>(), kCubeVOE / std::sqrt(2.0), 1e-9);  // sample sd of {x, 0}
  EXPECT_NEAR(j["summary"]["mean"]["scores"]["total"].get<double>(),
              (j["cases"][0]["scores"]["total"].get<double>() + 100.0) / 2, 1e-9);

  const auto t = lines(slurp(dir / "t.csv"));
  ASSERT_EQ(t.size(), 5u);  // header, two cases, mean, sd
  EXPECT_EQ(t[0].rfind("name,reference,segmentation,VOE,RVD,ASD,RMSD,MSD,score_VOE", 0), 0u) << t[0];
  EXPECT_EQ(t[1].rfind("shifted,", 0), 0u) << t[1];
  EXPECT_EQ(t[2].rfind("\"same, exactly\",", 0), 0u) << t[2];
  EXPECT_EQ(t[3].rfind("mean,", 0), 0u) << t[3];
  EXPECT_EQ(t[4].rfind("sd,", 0), 0u) << t[4];
}

TEST(EvaluateCli, BatchKeepsGoingPastABadCase) {
  fs::path dir = test::tempDir("evaluate-batch-bad");
  const std::string ref = Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "ref.nii.gz");
  std::ofstream(dir / "cases.csv") << ref << "," << ref << ",good\n" << ref << ",missing.nii.gz,bad\n";
  CliRun r = cli("evaluate --quiet --batch " + (dir / "cases.csv").string() + " --table " + (dir / "t.csv").string() +
              " --json " + (dir / "b.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("1 of 2"), std::string::npos) << r.err;
  const auto j = readJson(dir / "b.json");
  EXPECT_EQ(j["summary"]["count"], 1);
  EXPECT_NE(j["cases"][1]["error"].get<std::string>().find("missing.nii.gz"), std::string::npos);
  const auto t = lines(slurp(dir / "t.csv"));
  ASSERT_EQ(t.size(), 5u);
  EXPECT_NE(t[2].find("not found"), std::string::npos) << t[2];
}

namespace {
/// Count of `needle` in `text`.
size_t occurrences(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

/// Cases shifted by 0..3 voxels (the last is the worst) and one that fails.
fs::path writeShiftedBatch(const std::string& name) {
  fs::path dir = test::tempDir(name);
  Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "ref.nii.gz");
  std::ofstream csv(dir / "cases.csv");
  for (int k = 0; k <= 3; ++k) {
    Labelmap().box({2 + k, 2, 2}, {10, 10, 10}, 1).write(dir / ("shift" + std::to_string(k) + ".nii.gz"));
    csv << "ref.nii.gz,shift" << k << ".nii.gz,shift" << k << "\n";
  }
  csv << "ref.nii.gz,missing.nii.gz,broken\n";
  return dir;
}
} // namespace

TEST(EvaluateCli, BatchPlotsShowEveryCaseInEveryPanel) {
  const fs::path dir = writeShiftedBatch("evaluate-plots");
  CliRun r = cli("evaluate --quiet --batch " + (dir / "cases.csv").string() + " --plots " + (dir / "plots").string() +
                 " --json " + (dir / "b.json").string());
  EXPECT_EQ(r.code, 2) << r.err; // the broken case; plots are still written
  EXPECT_NE(r.out.find("worst case: shift3"), std::string::npos) << r.out;
  const std::string svg = slurp(dir / "plots" / "metrics.svg");
  ASSERT_FALSE(svg.empty());
  EXPECT_EQ(occurrences(svg, "<g class=\"panel\""), 6u);
  EXPECT_EQ(occurrences(svg, "class=\"point\""), 6u * 4u); // 4 successful cases per panel
  EXPECT_EQ(occurrences(svg, "class=\"box\""), 6u);
  for (const char* title : {"(a) VOE", "(b) RVD", "(c) ASD", "(d) RMSD", "(e) MSD", "(f) Total score"})
    EXPECT_NE(svg.find(std::string(">") + title + "<"), std::string::npos) << title;
  EXPECT_EQ(occurrences(svg, "<title>shift3: "), 6u);
  EXPECT_EQ(occurrences(svg, "broken"), 0u);
  // The VOE panel's points are the cases' VOE values; the mean ± sd is under the box.
  const auto j = readJson(dir / "b.json");
  const std::string voePanel = svg.substr(svg.find("data-index=\"0\""), svg.find("data-index=\"1\"") - svg.find("data-index=\"0\""));
  for (int k = 0; k < 4; ++k) {
    char value[64];
    std::snprintf(value, sizeof value, "data-value=\"%.10g\"", j["cases"][k]["VOE"].get<double>());
    EXPECT_NE(voePanel.find(value), std::string::npos) << value;
  }
  char mean[64];
  std::snprintf(mean, sizeof mean, "mean %.2f ± %.2f", j["summary"]["mean"]["VOE"].get<double>(),
                j["summary"]["sd"]["VOE"].get<double>());
  EXPECT_NE(voePanel.find(mean), std::string::npos) << mean;

  const std::smatch size = [&] {
    std::smatch m;
    std::regex_search(svg, m, std::regex("<svg [^>]*width=\"(\\d+)\" height=\"(\\d+)\""));
    return m;
  }();
  ASSERT_EQ(size.size(), 3u);
  const cv::Mat png = cv::imread((dir / "plots" / "metrics.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 2 * std::stoi(size[1]));
  EXPECT_EQ(png.rows, 2 * std::stoi(size[2]));
  cv::Mat gray, ink;
  cv::cvtColor(png, gray, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(gray < 200), png.total() / 100); // axes, boxes, points, text
}

TEST(EvaluateCli, HtmlReportIsSelfContainedAndNamesTheWorstCase) {
  const fs::path dir = writeShiftedBatch("evaluate-html");
  const fs::path html = dir / "report.html";
  CliRun r = cli("evaluate --quiet --batch " + (dir / "cases.csv").string() + " --html " + html.string() + " --json " +
                 (dir / "b.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  const std::string page = slurp(html);
  ASSERT_FALSE(page.empty());
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(occurrences(page, "<svg "), 1u);
  EXPECT_EQ(occurrences(page, "<link"), 0u);
  EXPECT_EQ(occurrences(page, "<script"), 0u);
  EXPECT_EQ(occurrences(page, " src="), 0u);
  EXPECT_NE(page.find("4 of 5 case(s) evaluated, 1 failed"), std::string::npos);
  EXPECT_NE(page.find("Worst case: <b>shift3</b>"), std::string::npos);
  EXPECT_EQ(occurrences(page, "<tr class=\"worst\">"), 1u);
  EXPECT_NE(page.find("<tr class=\"worst\"><td class=\"name\" title=\"" + (dir / "shift3.nii.gz").string() + "\">shift3</td>"),
            std::string::npos);
  EXPECT_EQ(occurrences(page, "<tr class=\"case\">"), 3u);
  EXPECT_EQ(occurrences(page, "<tr class=\"failed\">"), 1u);
  EXPECT_NE(page.find("missing.nii.gz"), std::string::npos);
  const auto j = readJson(dir / "b.json");
  char row[96];
  std::snprintf(row, sizeof row, "<td>%.2f ± %.2f</td>", j["summary"]["mean"]["ASD"].get<double>(),
                j["summary"]["sd"]["ASD"].get<double>());
  EXPECT_NE(page.find(row), std::string::npos) << row;
  std::snprintf(row, sizeof row, "<td class=\"extreme\">%.2f</td>", j["cases"][3]["MSD"].get<double>());
  EXPECT_NE(page.find(row), std::string::npos) << row; // shift3 has the largest MSD
}

TEST(EvaluateCli, PlotsAndHtmlNeedABatch) {
  fs::path dir = test::tempDir("evaluate-plots-single");
  const std::string ref = Labelmap().box({2, 2, 2}, {10, 10, 10}, 1).write(dir / "ref.nii.gz");
  CliRun r = cli("evaluate --quiet --reference " + ref + " --segmentation " + ref + " --plots " + (dir / "p").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--batch"), std::string::npos) << r.err;
  r = cli("evaluate --quiet --reference " + ref + " --segmentation " + ref + " --html " + (dir / "r.html").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir / "r.html"));
}
