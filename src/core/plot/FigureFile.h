#pragma once
// Writing a Figure to a file whose extension names the format.
#include <string>

#include "plot/Figure.h"

namespace hepatica::plot {

/// .svg → writeSvg, .png → writePng (case-insensitive); any other extension
/// throws io::IOError "<path>: unknown plot format ...".
void writeFigure(const Figure& figure, const std::string& path);

} // namespace hepatica::plot
