// Headless plotting: nice ticks, box statistics, the SVG's elements and their
// positions, and the PNG's size and pixels where bars and points are.
#include <cmath>
#include <map>
#include <regex>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "TestData.h"
#include "io/IOCommon.h"
#include "plot/BoxStatistics.h"
#include "plot/FigureLayout.h"
#include "plot/NiceTicks.h"
#include "plot/PngWriter.h"
#include "plot/SvgWriter.h"

using namespace hepatica::plot;

namespace {

/// Attribute maps of every <tag ...> element of class `role`.
std::vector<std::map<std::string, std::string>> elements(const std::string& svg, const std::string& tag,
                                                          const std::string& role) {
  std::vector<std::map<std::string, std::string>> out;
  const std::regex element("<" + tag + "\\s([^>]*)>");
  const std::regex attribute("([a-z0-9-]+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element); it != std::sregex_iterator(); ++it) {
    std::map<std::string, std::string> attrs;
    const std::string body = (*it)[1];
    for (auto a = std::sregex_iterator(body.begin(), body.end(), attribute); a != std::sregex_iterator(); ++a)
      attrs[(*a)[1]] = (*a)[2];
    if (attrs["class"] == role) out.push_back(attrs);
  }
  return out;
}

/// Texts of the <text> elements of class `role`.
std::vector<std::string> texts(const std::string& svg, const std::string& role) {
  std::vector<std::string> out;
  const std::regex text("<text [^>]*class=\"" + role + "\"[^>]*>([^<]*)</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), text); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

/// The SVG of panel `index` (its <g class="panel"> group).
std::string panelSvg(const std::string& svg, int index) {
  const std::string open = "<g class=\"panel\" data-index=\"" + std::to_string(index) + "\">";
  const size_t from = svg.find(open);
  EXPECT_NE(from, std::string::npos) << open;
  if (from == std::string::npos) return "";
  return svg.substr(from, svg.find("</g>", from) - from);
}

double num(const std::map<std::string, std::string>& a, const std::string& key) { return std::stod(a.at(key)); }

/// y pixel of a data value, interpolated from the SVG's own y tick marks.
double yOf(const std::string& svg, double value) {
  std::vector<std::pair<double, double>> ticks; // value, y
  for (const auto& t : elements(svg, "line", "tick"))
    if (t.at("data-axis") == "y") ticks.emplace_back(num(t, "data-value"), num(t, "y1"));
  EXPECT_GE(ticks.size(), 2u);
  const auto [v0, y0] = ticks.front();
  const auto [v1, y1] = ticks.back();
  return y0 + (value - v0) / (v1 - v0) * (y1 - y0);
}

Figure boxFigure() {
  Figure f;
  f.title = "Errors <per case>";
  Panel p;
  p.title = "(a) VOE";
  p.yLabel = "VOE [%]";
  p.categories = {"cases"};
  Distribution d;
  d.name = "VOE";
  d.values = {4.2, 5.0, 5.5, 6.1, 7.9, 12.0, INFINITY};
  p.distributions.push_back(d);
  f.panels.push_back(p);
  return f;
}

Figure barFigure() {
  Figure f;
  f.columns = 2;
  Panel bars;
  bars.title = "bars";
  bars.categories = {"A", "B", "C"};
  bars.bars.push_back({"ours", {3, 5, 2}, {0.5, 1, 0.2}, paletteColor(0)});
  bars.bars.push_back({"reference", {4, 4, 1}, {}, paletteColor(1)});
  Panel hist;
  hist.title = "histogram";
  hist.xLabel = "angle difference [°]";
  hist.histograms.push_back({"", {-30, -10, 10, 30}, {2, 10, 4}, paletteColor(2)});
  hist.lines.push_back({"fit", {-30, 0, 30}, {1, 9, 1}, paletteColor(5), true});
  f.panels = {bars, hist};
  return f;
}

} // namespace

TEST(NiceTicks, CoverTheRangeWithRoundSteps) {
  Ticks t = niceTicks(0, 9.3);
  EXPECT_DOUBLE_EQ(t.step, 2);
  EXPECT_DOUBLE_EQ(t.lo, 0);
  EXPECT_DOUBLE_EQ(t.hi, 10);
  EXPECT_EQ(t.values, (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(t.decimals, 0);

  t = niceTicks(-0.013, 0.047);
  EXPECT_NEAR(t.step, 0.02, 1e-15); // 0.06 / 4 = 0.015 rounds to 0.02
  EXPECT_NEAR(t.lo, -0.02, 1e-15);
  EXPECT_NEAR(t.hi, 0.06, 1e-15);
  EXPECT_EQ(t.values.size(), 5u);
  EXPECT_EQ(t.decimals, 2);
  EXPECT_EQ(formatTick(t.values[1], t.decimals), "0.00"); // exact zero, no "-0.00"

  t = niceTicks(65.3, 83.1);
  EXPECT_DOUBLE_EQ(t.step, 5);
  EXPECT_DOUBLE_EQ(t.lo, 65);
  EXPECT_DOUBLE_EQ(t.hi, 85);
}

TEST(NiceTicks, DegenerateAndFixedRanges) {
  Ticks t = niceTicks(7, 7);
  EXPECT_LT(t.lo, 7);
  EXPECT_GT(t.hi, 7);
  t = niceTicks(0, 0);
  EXPECT_LT(t.lo, 0);
  EXPECT_GT(t.hi, 0);
  EXPECT_THROW(niceTicks(0, INFINITY), std::invalid_argument);
  EXPECT_THROW(niceTicks(NAN, 1), std::invalid_argument);

  t = niceTicksWithin(-30, 30, 7);
  EXPECT_DOUBLE_EQ(t.lo, -30);
  EXPECT_DOUBLE_EQ(t.hi, 30);
  EXPECT_DOUBLE_EQ(t.step, 10);
  EXPECT_EQ(t.values, (std::vector<double>{-30, -20, -10, 0, 10, 20, 30}));
  t = niceTicksWithin(0.3, 1.7, 5);
  for (double v : t.values) {
    EXPECT_GE(v, 0.3);
    EXPECT_LE(v, 1.7);
  }
}

TEST(NiceTicks, TinyValuesAreLabelledInScientificNotation) {
  const Ticks t = niceTicks(0, 4e-12, 5);
  std::vector<std::string> labels;
  for (double v : t.values) labels.push_back(formatTick(v, t.decimals));
  EXPECT_EQ(labels.front(), "0");
  for (size_t i = 1; i < labels.size(); ++i) {
    EXPECT_NE(labels[i].find("e-12"), std::string::npos) << labels[i];
    EXPECT_LE(labels[i].size(), 7u) << labels[i];
    EXPECT_NE(labels[i], labels[i - 1]);
  }
  EXPECT_EQ(formatTick(1.5e-11, 13), "1.5e-11");
  EXPECT_EQ(formatTick(0.25, 2), "0.25"); // ordinary steps unchanged
}

TEST(BoxStatistics, QuartilesWhiskersAndNonFinite) {
  const BoxStatistics s = boxStatistics({9, 1, 2, 3, 4, 5, 6, 7, 8, 100, NAN, INFINITY});
  EXPECT_EQ(s.count, 10);
  EXPECT_EQ(s.nonFinite, 2);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 100);
  EXPECT_DOUBLE_EQ(s.q1, 3.25);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.q3, 7.75);
  EXPECT_DOUBLE_EQ(s.whiskerLow, 1);
  EXPECT_DOUBLE_EQ(s.whiskerHigh, 9); // 100 is beyond q3 + 1.5 IQR = 14.5
  EXPECT_DOUBLE_EQ(s.mean, 14.5);
  EXPECT_EQ(boxStatistics({}).count, 0);
  EXPECT_EQ(boxStatistics({NAN}).nonFinite, 1);
}

TEST(Svg, BoxPlotHasOnePointPerFiniteValueAtItsValue) {
  const std::string svg = svgDocument(boxFigure());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<title>Errors &lt;per case&gt;</title>"), std::string::npos);
  const auto points = elements(svg, "circle", "point");
  ASSERT_EQ(points.size(), 6u);
  for (const auto& p : points) EXPECT_NEAR(num(p, "cy"), yOf(svg, num(p, "data-value")), 0.02);
  const auto boxes = elements(svg, "rect", "box");
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(num(boxes[0], "data-median"), 5.8);
  EXPECT_DOUBLE_EQ(num(boxes[0], "data-q1"), 5.125);
  EXPECT_DOUBLE_EQ(num(boxes[0], "data-q3"), 7.45);
  EXPECT_NEAR(num(boxes[0], "y"), yOf(svg, 7.45), 0.02);
  EXPECT_NEAR(num(boxes[0], "y") + num(boxes[0], "height"), yOf(svg, 5.125), 0.02);
  const auto median = elements(svg, "line", "median");
  ASSERT_EQ(median.size(), 1u);
  EXPECT_NEAR(num(median[0], "y1"), yOf(svg, 5.8), 0.02);
  EXPECT_EQ(elements(svg, "line", "whisker").size(), 2u);
  // y ticks 4, 6, ..., 12 labelled as written; the category named on x.
  const auto labels = texts(svg, "tick-label");
  for (const char* t : {"4", "6", "8", "10", "12", "cases"})
    EXPECT_NE(std::find(labels.begin(), labels.end(), t), labels.end()) << t;
  EXPECT_EQ(texts(svg, "note"), std::vector<std::string>{"+1 not finite"});
  EXPECT_EQ(texts(svg, "panel-title"), std::vector<std::string>{"(a) VOE"});
  EXPECT_EQ(texts(svg, "axis-label"), std::vector<std::string>{"VOE [%]"});
}

TEST(Svg, BarsErrorBarsHistogramAndLine) {
  const Figure f = barFigure();
  const std::string svg = svgElement(f);
  EXPECT_NE(svg.find("width=\"720\" height=\"300\""), std::string::npos);
  const std::string barPanel = panelSvg(svg, 0), histPanel = panelSvg(svg, 1);
  const auto bars = elements(barPanel, "rect", "bar");
  ASSERT_EQ(bars.size(), 6u);
  for (const auto& b : bars) {
    EXPECT_NEAR(num(b, "y"), yOf(barPanel, num(b, "data-value")), 0.02);
    EXPECT_NEAR(num(b, "y") + num(b, "height"), yOf(barPanel, 0), 0.02); // bars stand on 0
  }
  for (const auto& b : elements(histPanel, "rect", "bin"))
    EXPECT_NEAR(num(b, "y"), yOf(histPanel, num(b, "data-count")), 0.02);
  EXPECT_EQ(elements(svg, "line", "error-bar").size(), 3u);
  EXPECT_EQ(elements(svg, "line", "error-cap").size(), 6u);
  const auto bins = elements(svg, "rect", "bin");
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(bins[1].at("data-count"), "10");
  EXPECT_EQ(elements(svg, "polyline", "line").size(), 1u);
  EXPECT_EQ(elements(svg, "circle", "marker").size(), 3u);
  const auto legend = texts(svg, "legend-label");
  EXPECT_EQ(legend, (std::vector<std::string>{"ours", "reference", "fit"}));
  const auto labels = texts(svg, "tick-label");
  for (const char* t : {"A", "B", "C", "-30", "-20", "0", "30"})
    EXPECT_NE(std::find(labels.begin(), labels.end(), t), labels.end()) << t;
  EXPECT_NE(svg.find("angle difference [°]"), std::string::npos);
}

TEST(Svg, LegendDoesNotCoverTheTallestBar) {
  Figure f;
  Panel p;
  p.categories = {"LHV", "MHV", "RHV"};
  p.bars.push_back({"all 11 landmarks", {2, 3, 10}, {}, paletteColor(0)});
  p.bars.push_back({"5 landmarks", {1, 4, 9.8}, {}, paletteColor(1)});
  f.panels = {p};
  const std::string svg = svgElement(f);
  const auto legend = elements(svg, "rect", "legend");
  ASSERT_EQ(legend.size(), 1u);
  const double legendL = num(legend[0], "x"), legendR = legendL + num(legend[0], "width");
  const double legendBottom = num(legend[0], "y") + num(legend[0], "height");
  int underLegend = 0;
  for (const auto& b : elements(svg, "rect", "bar")) {
    const double l = num(b, "x"), r = l + num(b, "width");
    if (r < legendL || l > legendR) continue;
    ++underLegend;
    EXPECT_GT(num(b, "y"), legendBottom) << "bar " << b.at("data-value") << " reaches into the legend";
  }
  EXPECT_GT(underLegend, 0); // the case this test is about: bars under the legend's corner

  // A range the caller fixed is kept even if the legend then covers data.
  f.panels[0].yMax = 10;
  const std::string fixed = svgElement(f);
  double topTick = -1;
  for (const auto& t : elements(fixed, "line", "tick"))
    if (t.at("data-axis") == "y") topTick = std::max(topTick, num(t, "data-value"));
  EXPECT_DOUBLE_EQ(topTick, 10);
}

TEST(Svg, InconsistentDescriptionsAreRefused) {
  Figure f = barFigure();
  f.panels[1].histograms[0].edges.pop_back();
  EXPECT_THROW(svgElement(f), std::invalid_argument);
  f = barFigure();
  f.panels[0].bars[0].values.push_back(1);
  EXPECT_THROW(svgElement(f), std::invalid_argument);
  f = boxFigure();
  f.panels[0].distributions[0].category = 3;
  EXPECT_THROW(svgElement(f), std::invalid_argument);
}

TEST(Png, DecodesWithScaledSizeAndInkWhereBarsAndPointsAre) {
  const Figure f = barFigure();
  const Drawing d = layoutFigure(f);
  const std::vector<std::uint8_t> bytes = encodePng(f, {2.0});
  const cv::Mat img = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 2 * d.width);
  EXPECT_EQ(img.rows, 2 * d.height);
  auto at = [&](Point p) { return img.at<cv::Vec3b>(int(p.y * 2), int(p.x * 2)); };
  EXPECT_EQ(at({1, 1}), cv::Vec3b(255, 255, 255));
  int checked = 0;
  for (const Shape& s : d.shapes) {
    if (s.role == "bar" || s.role == "bin") {
      const Point centre{(s.points[0].x + s.points[1].x) / 2, (s.points[0].y + s.points[1].y) / 2};
      const cv::Vec3b px = at(centre);
      EXPECT_NEAR(px[0], s.fill->b, 2) << s.role;
      EXPECT_NEAR(px[1], s.fill->g, 2) << s.role;
      EXPECT_NEAR(px[2], s.fill->r, 2) << s.role;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9);

  // Points are rings of their colour: the ring (radius 3.2) differs from white.
  const Figure box = boxFigure();
  const Drawing bd = layoutFigure(box);
  const cv::Mat boxImg = cv::imdecode(encodePng(box, {1.0}), cv::IMREAD_COLOR);
  ASSERT_EQ(boxImg.cols, bd.width);
  int rings = 0;
  for (const Shape& s : bd.shapes) {
    if (s.role != "point") continue;
    const cv::Vec3b px = boxImg.at<cv::Vec3b>(int(std::lround(s.points[0].y)), int(std::lround(s.points[0].x + s.radius)));
    EXPECT_LT(int(px[0]) + px[1] + px[2], 3 * 230);
    ++rings;
  }
  EXPECT_EQ(rings, 6);
}

TEST(Png, WritesFilesAndRejectsBadPaths) {
  const auto dir = hepatica::test::tempDir("plot");
  const std::string png = (dir / "f.png").string(), svg = (dir / "f.svg").string();
  writePng(boxFigure(), png);
  writeSvg(boxFigure(), svg);
  EXPECT_FALSE(cv::imread(png).empty());
  EXPECT_THROW(writePng(boxFigure(), (dir / "missing" / "f.png").string()), hepatica::io::IOError);
  EXPECT_EQ(asciiForRaster("12.5 ± 3°, µm², [°] — π"), "12.5 +/- 3 deg, um^2, [deg] - ?");
}
