#include "plot/FigureLayout.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "plot/BoxStatistics.h"
#include "plot/NiceTicks.h"

namespace hepatica::plot {

Color paletteColor(int index) {
  static const Color colors[] = {{0, 114, 178}, {230, 159, 0},  {0, 158, 115}, {204, 121, 167},
                                 {86, 180, 233}, {213, 94, 0},  {240, 228, 66}, {0, 0, 0}};
  return colors[((index % 8) + 8) % 8];
}

double textWidth(const std::string& text, double fontSize) {
  size_t chars = 0;
  for (unsigned char c : text)
    if ((c & 0xC0) != 0x80) ++chars; // count UTF-8 code points, not bytes
  return 0.55 * fontSize * double(chars);
}

namespace {

const Color kInk{40, 40, 40}, kGrid{225, 225, 225}, kWhite{255, 255, 255};

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// Data range of one axis, grown by each value.
struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

void validate(const Panel& p) {
  const size_t nc = p.categories.size();
  for (const auto& d : p.distributions) {
    if (d.category < 0 || size_t(d.category) >= std::max<size_t>(nc, 1))
      throw std::invalid_argument("distribution '" + d.name + "' has category " + std::to_string(d.category) +
                                  " but the panel has " + std::to_string(nc) + " categories");
    if (!d.pointLabels.empty() && d.pointLabels.size() != d.values.size())
      throw std::invalid_argument("distribution '" + d.name + "': point labels do not match its values");
  }
  for (const auto& h : p.histograms)
    if (h.edges.size() != h.counts.size() + 1 || h.counts.empty())
      throw std::invalid_argument("histogram '" + h.name + "': needs counts.size() + 1 edges (" +
                                  std::to_string(h.edges.size()) + " edges, " + std::to_string(h.counts.size()) +
                                  " counts)");
  for (const auto& b : p.bars)
    if (b.values.size() != nc || (!b.errors.empty() && b.errors.size() != nc))
      throw std::invalid_argument("bar series '" + b.name + "': needs one value (and error) per category (" +
                                  std::to_string(nc) + ")");
  for (const auto& l : p.lines)
    if (l.x.size() != l.y.size()) throw std::invalid_argument("line '" + l.name + "': x and y differ in length");
  if (!p.distributions.empty() || !p.bars.empty()) {
    if (!p.histograms.empty() || !p.lines.empty())
      throw std::invalid_argument("panel '" + p.title + "' mixes a categorical and a numeric x axis");
  }
}

bool categorical(const Panel& p) { return !p.distributions.empty() || !p.bars.empty(); }

Range yData(const Panel& p) {
  Range r;
  for (const auto& d : p.distributions)
    for (double v : d.values) r.add(v);
  for (const auto& h : p.histograms) {
    r.add(0);
    for (double c : h.counts) r.add(c);
  }
  for (const auto& b : p.bars) {
    r.add(0);
    for (size_t i = 0; i < b.values.size(); ++i) {
      const double e = b.errors.empty() ? 0 : std::abs(b.errors[i]);
      r.add(b.values[i] + e);
      r.add(b.values[i] - e);
    }
  }
  for (const auto& l : p.lines)
    for (double v : l.y) r.add(v);
  return r;
}

Range xData(const Panel& p) {
  Range r;
  for (const auto& h : p.histograms)
    for (double e : h.edges) r.add(e);
  for (const auto& l : p.lines)
    for (double v : l.x) r.add(v);
  return r;
}

Ticks axisTicks(Range data, std::optional<double> fixedLo, std::optional<double> fixedHi, int target) {
  if (data.empty()) data = Range{0, 1};
  if (fixedLo && fixedHi) return niceTicksWithin(*fixedLo, *fixedHi, target);
  Ticks t = niceTicks(fixedLo.value_or(data.lo), fixedHi.value_or(data.hi), target);
  if (fixedLo || fixedHi) t = niceTicksWithin(fixedLo.value_or(t.lo), fixedHi.value_or(t.hi), target);
  return t;
}

/// Builds the shapes of one panel inside its cell of the figure.
class PanelPainter {
public:
  PanelPainter(const Panel& p, int index, const Figure& f, double x0, double y0, std::vector<Shape>& out)
      : p_(p), index_(index), font_(f.fontSize), out_(out) {
    validate(p);
    const double tickFont = 0.85 * font_;
    yTicks_ = axisTicks(yData(p), p.yMin, p.yMax, 6);
    legendEntries_ = legendEntries(p);
    const double top = 12 + (p.title.empty() ? 0 : 1.6 * font_);
    const double bottom = 6 + 1.3 * tickFont + (p.xLabel.empty() ? 0 : 1.5 * font_) + 6;
    cell_ = {x0, y0, double(f.panelWidth), double(f.panelHeight)};
    plotT_ = y0 + top;
    plotB_ = y0 + f.panelHeight - bottom;
    makeRoomForLegend();
    double labelW = 0;
    for (double v : yTicks_.values) labelW = std::max(labelW, textWidth(formatTick(v, yTicks_.decimals), tickFont));
    const double left = 10 + (p.yLabel.empty() ? 0 : 1.4 * font_) + 1.2 * labelW + 8; // raster digits run wider
    plotL_ = x0 + left;
    plotR_ = x0 + f.panelWidth - 14;
    if (categorical(p)) {
      const double n = double(std::max<size_t>(p.categories.size(), 1));
      xLo_ = -0.5;
      xHi_ = n - 0.5;
    } else {
      xTicks_ = axisTicks(xData(p), p.xMin, p.xMax, 7);
      xLo_ = xTicks_.lo;
      xHi_ = xTicks_.hi;
    }
  }

  void paint() {
    grid();
    for (const auto& h : p_.histograms) histogram(h);
    barGroups();
    distributions();
    for (const auto& l : p_.lines) line(l);
    axes();
    legend();
  }

private:
  double X(double v) const { return plotL_ + (v - xLo_) / (xHi_ - xLo_) * (plotR_ - plotL_); }
  double Y(double v) const { return plotB_ - (v - yTicks_.lo) / (yTicks_.hi - yTicks_.lo) * (plotB_ - plotT_); }
  double clampY(double y) const { return std::clamp(y, plotT_, plotB_); }

  Shape& add(Shape s) {
    s.panel = index_;
    out_.push_back(std::move(s));
    return out_.back();
  }
  Shape& lineShape(Point a, Point b, Color c, double w, const std::string& role) {
    Shape s;
    s.kind = Shape::Kind::Line;
    s.points = {a, b};
    s.stroke = c;
    s.strokeWidth = w;
    s.role = role;
    return add(std::move(s));
  }
  Shape& rect(Point tl, Point br, std::optional<Color> fill, std::optional<Color> stroke, const std::string& role) {
    Shape s;
    s.kind = Shape::Kind::Rect;
    s.points = {{std::min(tl.x, br.x), std::min(tl.y, br.y)}, {std::max(tl.x, br.x), std::max(tl.y, br.y)}};
    s.fill = fill;
    s.stroke = stroke;
    s.role = role;
    return add(std::move(s));
  }
  Shape& text(Point at, const std::string& t, double size, Anchor a, const std::string& role) {
    Shape s;
    s.kind = Shape::Kind::Text;
    s.points = {at};
    s.text = t;
    s.fontSize = size;
    s.anchor = a;
    s.stroke = kInk;
    s.role = role;
    return add(std::move(s));
  }
  Shape& circle(Point c, double r, Color color, const std::string& role) {
    Shape s;
    s.kind = Shape::Kind::Circle;
    s.points = {c};
    s.radius = r;
    s.stroke = color;
    s.fill = kWhite;
    s.strokeWidth = 1.5;
    s.role = role;
    return add(std::move(s));
  }

  void grid() {
    for (double v : yTicks_.values) lineShape({plotL_, Y(v)}, {plotR_, Y(v)}, kGrid, 1, "grid");
  }

  void axes() {
    const double tickFont = 0.85 * font_;
    lineShape({plotL_, plotT_}, {plotL_, plotB_}, kInk, 1, "axis");
    lineShape({plotL_, plotB_}, {plotR_, plotB_}, kInk, 1, "axis");
    for (double v : yTicks_.values) {
      lineShape({plotL_ - 4, Y(v)}, {plotL_, Y(v)}, kInk, 1, "tick").data = {{"axis", "y"}, {"value", num(v)}};
      text({plotL_ - 6, Y(v) + 0.35 * tickFont}, formatTick(v, yTicks_.decimals), tickFont, Anchor::End,
           "tick-label")
          .data = {{"axis", "y"}};
    }
    const double labelY = plotB_ + 6 + tickFont;
    if (categorical(p_)) {
      for (size_t i = 0; i < p_.categories.size(); ++i) {
        lineShape({X(double(i)), plotB_}, {X(double(i)), plotB_ + 4}, kInk, 1, "tick").data = {{"axis", "x"}};
        text({X(double(i)), labelY}, p_.categories[i], tickFont, Anchor::Middle, "tick-label").data = {{"axis", "x"}};
      }
    } else {
      for (double v : xTicks_.values) {
        lineShape({X(v), plotB_}, {X(v), plotB_ + 4}, kInk, 1, "tick").data = {{"axis", "x"}, {"value", num(v)}};
        text({X(v), labelY}, formatTick(v, xTicks_.decimals), tickFont, Anchor::Middle, "tick-label").data = {
            {"axis", "x"}};
      }
    }
    if (!p_.xLabel.empty())
      text({(plotL_ + plotR_) / 2, cell_[1] + cell_[3] - 8}, p_.xLabel, font_, Anchor::Middle, "axis-label");
    if (!p_.yLabel.empty()) {
      Shape& s = text({cell_[0] + 8 + font_, (plotT_ + plotB_) / 2}, p_.yLabel, font_, Anchor::Middle, "axis-label");
      s.vertical = true;
    }
    if (!p_.title.empty()) {
      Shape& s = text({(plotL_ + plotR_) / 2, cell_[1] + 6 + 1.2 * font_}, p_.title, 1.1 * font_, Anchor::Middle,
                      "panel-title");
      s.bold = true;
    }
  }

  void histogram(const Histogram& h) {
    for (size_t i = 0; i < h.counts.size(); ++i) {
      const double x0 = std::max(X(h.edges[i]), plotL_), x1 = std::min(X(h.edges[i + 1]), plotR_);
      if (x1 <= x0) continue;
      Shape& s = rect({x0, clampY(Y(h.counts[i]))}, {x1, clampY(Y(0))}, h.color, kWhite, "bin");
      s.strokeWidth = 0.5;
      s.data = {{"count", num(h.counts[i])}, {"from", num(h.edges[i])}, {"to", num(h.edges[i + 1])}};
      s.tooltip = formatTick(h.edges[i], 2) + " .. " + formatTick(h.edges[i + 1], 2) + ": " + num(h.counts[i]);
    }
  }

  void barGroups() {
    if (p_.bars.empty()) return;
    const double group = 0.8, width = group / double(p_.bars.size());
    const double base = std::clamp(0.0, yTicks_.lo, yTicks_.hi);
    for (size_t s = 0; s < p_.bars.size(); ++s) {
      const BarSeries& b = p_.bars[s];
      for (size_t c = 0; c < b.values.size(); ++c) {
        if (!std::isfinite(b.values[c])) continue;
        const double left = double(c) - group / 2 + double(s) * width;
        Shape& r = rect({X(left), clampY(Y(b.values[c]))}, {X(left + width), Y(base)}, b.color, std::nullopt, "bar");
        r.data = {{"value", num(b.values[c])}, {"category", p_.categories[c]}};
        r.tooltip = b.name + " " + p_.categories[c] + ": " + num(b.values[c]);
        if (b.errors.empty() || !std::isfinite(b.errors[c])) continue;
        const double xm = X(left + width / 2), cap = 0.25 * (X(width) - X(0));
        const double hi = clampY(Y(b.values[c] + std::abs(b.errors[c])));
        const double lo = clampY(Y(b.values[c] - std::abs(b.errors[c])));
        lineShape({xm, hi}, {xm, lo}, kInk, 1.2, "error-bar").data = {{"error", num(b.errors[c])}};
        lineShape({xm - cap, hi}, {xm + cap, hi}, kInk, 1.2, "error-cap");
        lineShape({xm - cap, lo}, {xm + cap, lo}, kInk, 1.2, "error-cap");
      }
    }
  }

  void distributions() {
    // Distributions sharing a category sit side by side within 0.8 of its width.
    std::vector<int> perCategory(std::max<size_t>(p_.categories.size(), 1), 0), slot(p_.distributions.size());
    for (size_t i = 0; i < p_.distributions.size(); ++i) slot[i] = perCategory[p_.distributions[i].category]++;
    for (size_t i = 0; i < p_.distributions.size(); ++i) {
      const Distribution& d = p_.distributions[i];
      const double w = 0.8 / perCategory[d.category];
      distribution(d, double(d.category) - 0.4 + w * (slot[i] + 0.5), w);
    }
  }

  /// Box on the left half of its slot, the points on the right half.
  void distribution(const Distribution& d, double centre, double slotWidth) {
    const BoxStatistics s = boxStatistics(d.values);
    const double boxL = centre - 0.42 * slotWidth, boxR = centre - 0.04 * slotWidth, boxM = (boxL + boxR) / 2;
    if (s.count > 0) {
      const Color light{std::uint8_t(255 - (255 - d.color.r) / 3), std::uint8_t(255 - (255 - d.color.g) / 3),
                        std::uint8_t(255 - (255 - d.color.b) / 3)};
      lineShape({X(boxM), Y(s.whiskerHigh)}, {X(boxM), Y(s.q3)}, kInk, 1.2, "whisker").data = {
          {"value", num(s.whiskerHigh)}};
      lineShape({X(boxM), Y(s.q1)}, {X(boxM), Y(s.whiskerLow)}, kInk, 1.2, "whisker").data = {
          {"value", num(s.whiskerLow)}};
      const double capL = X(boxM - 0.1 * slotWidth), capR = X(boxM + 0.1 * slotWidth);
      lineShape({capL, Y(s.whiskerHigh)}, {capR, Y(s.whiskerHigh)}, kInk, 1.2, "whisker-cap");
      lineShape({capL, Y(s.whiskerLow)}, {capR, Y(s.whiskerLow)}, kInk, 1.2, "whisker-cap");
      Shape& box = rect({X(boxL), Y(s.q3)}, {X(boxR), Y(s.q1)}, light, d.color, "box");
      box.strokeWidth = 1.2;
      box.data = {{"q1", num(s.q1)}, {"median", num(s.median)}, {"q3", num(s.q3)}, {"count", num(s.count)}};
      box.tooltip = d.name + ": median " + num(s.median) + ", quartiles " + num(s.q1) + " .. " + num(s.q3);
      lineShape({X(boxL), Y(s.median)}, {X(boxR), Y(s.median)}, kInk, 2, "median").data = {{"value", num(s.median)}};
    }
    int drawn = 0;
    for (size_t k = 0; k < d.values.size(); ++k) {
      const double v = d.values[k];
      if (!std::isfinite(v)) continue;
      // Deterministic spread (golden-ratio sequence) so equal values stay visible.
      const double jitter = std::fmod(0.5 + 0.618033988749895 * double(drawn++), 1.0);
      const double x = centre + slotWidth * (0.06 + 0.34 * jitter);
      Shape& c = circle({X(x), Y(v)}, 3.2, d.color, "point");
      c.data = {{"value", num(v)}};
      c.tooltip = (d.pointLabels.empty() ? d.name : d.pointLabels[k]) + ": " + num(v);
    }
    if (s.nonFinite > 0)
      text({X(centre), plotT_ + 0.9 * font_}, "+" + std::to_string(s.nonFinite) + " not finite", 0.8 * font_,
           Anchor::Middle, "note");
  }

  void line(const LineSeries& l) {
    Shape s;
    s.kind = Shape::Kind::Polyline;
    for (size_t i = 0; i < l.x.size(); ++i)
      if (std::isfinite(l.x[i]) && std::isfinite(l.y[i])) s.points.push_back({X(l.x[i]), clampY(Y(l.y[i]))});
    s.stroke = l.color;
    s.strokeWidth = 2;
    s.role = "line";
    s.tooltip = l.name;
    const std::vector<Point> pts = s.points;
    add(std::move(s));
    if (l.markers)
      for (const Point& p : pts) circle(p, 3, l.color, "marker");
  }

  static std::vector<std::pair<std::string, Color>> legendEntries(const Panel& p) {
    std::vector<std::pair<std::string, Color>> entries;
    if (!p.legend) return entries;
    auto addEntry = [&](const std::string& name, Color c) {
      if (!name.empty()) entries.emplace_back(name, c);
    };
    for (const auto& b : p.bars) addEntry(b.name, b.color);
    for (const auto& h : p.histograms) addEntry(h.name, h.color);
    for (const auto& l : p.lines) addEntry(l.name, l.color);
    // Distributions get a legend only when categories hold several (else the axis names them).
    if (p.distributions.size() > std::max<size_t>(p.categories.size(), 1))
      for (const auto& d : p.distributions) addEntry(d.name, d.color);
    return entries;
  }

  double legendRow() const { return 1.35 * 0.85 * font_; }
  /// Pixels from the plot's top edge to the legend's bottom edge.
  double legendDepth() const { return legendEntries_.empty() ? 0 : 6 + legendRow() * double(legendEntries_.size()) + 6; }

  /// The legend sits in the top right corner; rather than let it cover the
  /// tallest bar or point, the y axis grows until the data stays below it.
  /// A range the caller fixed is left alone.
  void makeRoomForLegend() {
    if (legendEntries_.empty() || p_.yMax) return;
    const Range data = yData(p_);
    if (data.empty() || data.hi <= yTicks_.lo) return;
    const double height = plotB_ - plotT_, free = height - legendDepth() - 4;
    if (free <= 0.25 * height) return; // a legend this tall cannot be avoided by scaling
    for (int attempt = 0; attempt < 4; ++attempt) {
      const double top = (data.hi - yTicks_.lo) / (yTicks_.hi - yTicks_.lo) * height;
      if (top <= free) return;
      const double hi = yTicks_.lo + (data.hi - yTicks_.lo) * height / free;
      yTicks_ = axisTicks(Range{data.lo, hi}, p_.yMin, std::nullopt, 6);
    }
  }

  void legend() {
    const auto& entries = legendEntries_;
    if (entries.empty()) return;
    const double size = 0.85 * font_, row = legendRow();
    double w = 0;
    for (const auto& e : entries) w = std::max(w, textWidth(e.first, size));
    const double x1 = plotR_ - 6, x0 = x1 - w - 30, y0 = plotT_ + 6;
    Shape& frame = rect({x0, y0}, {x1, y0 + row * double(entries.size()) + 6}, kWhite, kGrid, "legend");
    frame.strokeWidth = 1;
    for (size_t i = 0; i < entries.size(); ++i) {
      const double y = y0 + 3 + row * (double(i) + 0.5);
      rect({x0 + 6, y - 0.3 * size}, {x0 + 18, y + 0.3 * size}, entries[i].second, std::nullopt, "legend-key");
      text({x0 + 24, y + 0.35 * size}, entries[i].first, size, Anchor::Start, "legend-label");
    }
  }

  const Panel& p_;
  int index_;
  double font_;
  std::vector<Shape>& out_;
  std::array<double, 4> cell_{};
  double plotL_ = 0, plotR_ = 0, plotT_ = 0, plotB_ = 0, xLo_ = 0, xHi_ = 1;
  Ticks yTicks_, xTicks_;
  std::vector<std::pair<std::string, Color>> legendEntries_;
};

} // namespace

Drawing layoutFigure(const Figure& f) {
  if (f.columns < 1 || f.panelWidth < 120 || f.panelHeight < 100)
    throw std::invalid_argument("figure needs columns >= 1 and panels of at least 120 x 100 pixels");
  Drawing d;
  const int columns = std::max(1, std::min<int>(f.columns, int(std::max<size_t>(f.panels.size(), 1))));
  const int rows = int((f.panels.size() + columns - 1) / columns);
  const double titleH = f.title.empty() ? 0 : 2.2 * f.fontSize;
  d.width = columns * f.panelWidth;
  d.height = int(std::ceil(titleH)) + std::max(rows, 1) * f.panelHeight;
  if (!f.title.empty()) {
    Shape s;
    s.kind = Shape::Kind::Text;
    s.points = {{d.width / 2.0, 1.5 * f.fontSize}};
    s.text = f.title;
    s.fontSize = 1.25 * f.fontSize;
    s.anchor = Anchor::Middle;
    s.bold = true;
    s.stroke = kInk;
    s.role = "figure-title";
    d.shapes.push_back(s);
  }
  for (size_t i = 0; i < f.panels.size(); ++i) {
    const double x0 = double(int(i) % columns) * f.panelWidth;
    const double y0 = std::ceil(titleH) + double(int(i) / columns) * f.panelHeight;
    PanelPainter(f.panels[i], int(i), f, x0, y0, d.shapes).paint();
  }
  return d;
}

} // namespace hepatica::plot
