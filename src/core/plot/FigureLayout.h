#pragma once
// Lays a Figure out as positioned shapes in pixels (y down), the common
// ground of the SVG and PNG writers. Each shape carries its role ("box",
// "point", "bar", "tick-label", ...) and the data value it stands for, so the
// SVG keeps them as classes and data attributes.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plot/Figure.h"

namespace hepatica::plot {

struct Point {
  double x = 0, y = 0;
};

enum class Anchor { Start, Middle, End };

struct Shape {
  enum class Kind { Line, Polyline, Rect, Circle, Text };
  Kind kind = Kind::Line;
  std::vector<Point> points; // Line/Polyline: the vertices; Rect: top-left, bottom-right; Circle, Text: one
  double radius = 0;
  std::optional<Color> stroke, fill;
  double strokeWidth = 1;
  std::string text;
  double fontSize = 12;
  Anchor anchor = Anchor::Start;
  bool vertical = false; // text read bottom to top
  bool bold = false;
  std::string role;
  int panel = -1; // index into Figure::panels; -1 = the figure itself (its title)
  std::string tooltip;
  std::vector<std::pair<std::string, std::string>> data; // written as data-<key> in SVG
};

struct Drawing {
  int width = 0, height = 0;
  Color background{255, 255, 255};
  std::vector<Shape> shapes; // in drawing order
};

/// Throws std::invalid_argument for an inconsistent description (histogram
/// edges that do not match its counts, bar values that do not match the
/// categories, a distribution outside the categories, lines of unequal x and y).
Drawing layoutFigure(const Figure& figure);

/// Approximate width of a text in the writers' sans-serif font (0.55 em per
/// character), for margins and legends.
double textWidth(const std::string& text, double fontSize);

} // namespace hepatica::plot
