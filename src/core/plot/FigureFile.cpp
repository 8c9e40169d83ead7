#include "plot/FigureFile.h"

#include "io/IOCommon.h"
#include "plot/PngWriter.h"
#include "plot/SvgWriter.h"

namespace hepatica::plot {

void writeFigure(const Figure& figure, const std::string& path) {
  const std::string lower = io::detail::lower(path);
  if (io::detail::endsWith(lower, ".svg")) writeSvg(figure, path);
  else if (io::detail::endsWith(lower, ".png")) writePng(figure, path);
  else throw io::IOError(path, "unknown plot format (use .png or .svg)");
}

} // namespace hepatica::plot
