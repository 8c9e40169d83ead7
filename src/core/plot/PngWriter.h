#pragma once
// A Figure rasterised with OpenCV (anti-aliased lines, polygons and Hershey
// text) and encoded as PNG.
#include <cstdint>
#include <string>
#include <vector>

#include "plot/Figure.h"

namespace hepatica::plot {

struct PngOptions {
  double scale = 2; // pixels per SVG unit: the PNG is (scale * width) x (scale * height)
};

/// The encoded PNG file.
std::vector<std::uint8_t> encodePng(const Figure& figure, const PngOptions& options = {});
/// Writes encodePng atomically; io::IOError "<path>: <reason>" on failure.
void writePng(const Figure& figure, const std::string& path, const PngOptions& options = {});

/// The raster font has ASCII only: degree, plus-minus, micro, superscript two
/// and dashes become "deg" (" deg" after a digit), "+/-", "u", "^2" and "-"; other non-ASCII
/// characters become '?'.
std::string asciiForRaster(const std::string& text);

} // namespace hepatica::plot
