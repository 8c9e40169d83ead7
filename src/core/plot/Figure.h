#pragma once
// A small, toolkit-free chart description: a figure of panels, each with box
// and strip plots of distributions, histograms, grouped bars with error bars
// or lines. Laid out once (FigureLayout.h) and written as SVG or PNG
// (SvgWriter.h, PngWriter.h), so both files show the same picture.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hepatica::plot {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// Colours of successive series (colour-blind safe, after Okabe & Ito).
Color paletteColor(int index);

/// One box (quartiles, whiskers at 1.5 IQR) with every value drawn as a point
/// beside it, at category `category` of the panel.
struct Distribution {
  std::string name; // tooltip / legend
  int category = 0;
  std::vector<double> values; // non-finite values are not drawn, but counted under the box
  std::vector<std::string> pointLabels; // optional, one per value (SVG <title> of each point)
  Color color = paletteColor(0);
};

/// Counts per bin; edges has counts.size() + 1 increasing entries.
struct Histogram {
  std::string name;
  std::vector<double> edges;
  std::vector<double> counts;
  Color color = paletteColor(0);
};

/// One bar per category, grouped with the other bar series of the panel;
/// errors (optional, same length) are drawn as ± whiskers.
struct BarSeries {
  std::string name;
  std::vector<double> values;
  std::vector<double> errors;
  Color color = paletteColor(0);
};

struct LineSeries {
  std::string name;
  std::vector<double> x, y;
  Color color = paletteColor(0);
  bool markers = false;
};

struct Panel {
  std::string title, xLabel, yLabel;
  /// Categorical x axis (box and bar plots); empty = numeric x axis.
  std::vector<std::string> categories;
  std::vector<Distribution> distributions;
  std::vector<Histogram> histograms;
  std::vector<BarSeries> bars;
  std::vector<LineSeries> lines;
  /// Fixed axis ranges; unset = from the data, widened to nice ticks.
  std::optional<double> xMin, xMax, yMin, yMax;
  bool legend = true; // drawn when at least one series has a name
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int columns = 3;       // panels per row
  int panelWidth = 360;  // pixels (SVG user units) per panel, including its margins
  int panelHeight = 300;
  double fontSize = 13;  // pixels; titles are 1.2x, tick labels 0.85x
};

} // namespace hepatica::plot
