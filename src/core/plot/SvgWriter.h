#pragma once
// A Figure as SVG 1.1 text: one element per laid-out shape, with its role as
// class and its data value as data-* attributes (tooltips as <title>).
#include <string>

#include "plot/Figure.h"

namespace hepatica::plot {

/// The <svg> element alone (for inlining into HTML).
std::string svgElement(const Figure& figure);
/// A standalone SVG document (XML declaration + the element).
std::string svgDocument(const Figure& figure);
/// Writes svgDocument atomically; io::IOError "<path>: <reason>" on failure.
void writeSvg(const Figure& figure, const std::string& path);

/// `text` with &, <, >, " and ' escaped for XML/HTML.
std::string escapeXml(const std::string& text);

} // namespace hepatica::plot
