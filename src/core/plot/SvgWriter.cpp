#include "plot/SvgWriter.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/IOCommon.h"
#include "io/TextFile.h"
#include "plot/FigureLayout.h"

namespace hepatica::plot {

std::string escapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
    case '&': out += "&amp;"; break;
    case '<': out += "&lt;"; break;
    case '>': out += "&gt;"; break;
    case '"': out += "&quot;"; break;
    case '\'': out += "&#39;"; break;
    default: out += c;
    }
  }
  return out;
}

namespace {

std::string n(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string color(const std::optional<Color>& c) {
  if (!c) return "none";
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c->r, c->g, c->b);
  return buf;
}

std::string attributes(const Shape& s) {
  std::string a = " class=\"" + escapeXml(s.role) + "\"";
  for (const auto& [key, value] : s.data) a += " data-" + key + "=\"" + escapeXml(value) + "\"";
  return a;
}

std::string paint(const Shape& s) {
  std::string a = " fill=\"" + color(s.fill) + "\" stroke=\"" + color(s.stroke) + "\"";
  if (s.stroke) a += " stroke-width=\"" + n(s.strokeWidth) + "\"";
  return a;
}

/// Closes an element, with its tooltip as a <title> child when it has one.
std::string close(const std::string& tag, const Shape& s) {
  if (s.tooltip.empty()) return "/>\n";
  return "><title>" + escapeXml(s.tooltip) + "</title></" + tag + ">\n";
}

void element(std::ostringstream& out, const Shape& s) {
  switch (s.kind) {
  case Shape::Kind::Line:
    out << "<line x1=\"" << n(s.points[0].x) << "\" y1=\"" << n(s.points[0].y) << "\" x2=\"" << n(s.points[1].x)
        << "\" y2=\"" << n(s.points[1].y) << "\" stroke=\"" << color(s.stroke) << "\" stroke-width=\""
        << n(s.strokeWidth) << "\"" << attributes(s) << close("line", s);
    break;
  case Shape::Kind::Polyline: {
    out << "<polyline points=\"";
    for (size_t i = 0; i < s.points.size(); ++i) out << (i ? " " : "") << n(s.points[i].x) << "," << n(s.points[i].y);
    out << "\" fill=\"none\" stroke=\"" << color(s.stroke) << "\" stroke-width=\"" << n(s.strokeWidth)
        << "\" stroke-linejoin=\"round\"" << attributes(s) << close("polyline", s);
    break;
  }
  case Shape::Kind::Rect:
    out << "<rect x=\"" << n(s.points[0].x) << "\" y=\"" << n(s.points[0].y) << "\" width=\""
        << n(s.points[1].x - s.points[0].x) << "\" height=\"" << n(s.points[1].y - s.points[0].y) << "\"" << paint(s)
        << attributes(s) << close("rect", s);
    break;
  case Shape::Kind::Circle:
    out << "<circle cx=\"" << n(s.points[0].x) << "\" cy=\"" << n(s.points[0].y) << "\" r=\"" << n(s.radius) << "\""
        << paint(s) << attributes(s) << close("circle", s);
    break;
  case Shape::Kind::Text: {
    const char* anchor = s.anchor == Anchor::Start ? "start" : s.anchor == Anchor::Middle ? "middle" : "end";
    out << "<text x=\"" << n(s.points[0].x) << "\" y=\"" << n(s.points[0].y) << "\" font-size=\"" << n(s.fontSize)
        << "\" text-anchor=\"" << anchor << "\" fill=\"" << color(s.stroke) << "\"";
    if (s.bold) out << " font-weight=\"bold\"";
    if (s.vertical)
      out << " transform=\"rotate(-90 " << n(s.points[0].x) << " " << n(s.points[0].y) << ")\"";
    out << attributes(s) << ">" << escapeXml(s.text) << "</text>\n";
    break;
  }
  }
}

} // namespace

std::string svgElement(const Figure& figure) {
  const Drawing d = layoutFigure(figure);
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << d.width << "\" height=\"" << d.height
      << "\" viewBox=\"0 0 " << d.width << " " << d.height
      << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  if (!figure.title.empty()) out << "<title>" << escapeXml(figure.title) << "</title>\n";
  out << "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" << d.width << "\" height=\"" << d.height
      << "\" fill=\"" << color(d.background) << "\"/>\n";
  // Each panel's shapes are contiguous: one <g class="panel"> each.
  int panel = -1;
  for (const Shape& s : d.shapes) {
    if (s.panel != panel) {
      if (panel >= 0) out << "</g>\n";
      panel = s.panel;
      if (panel >= 0) out << "<g class=\"panel\" data-index=\"" << panel << "\">\n";
    }
    element(out, s);
  }
  if (panel >= 0) out << "</g>\n";
  out << "</svg>\n";
  return out.str();
}

std::string svgDocument(const Figure& figure) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svgElement(figure);
}

void writeSvg(const Figure& figure, const std::string& path) {
  const std::string text = svgDocument(figure);
  io::writeTextFile(path, text);
}

} // namespace hepatica::plot
