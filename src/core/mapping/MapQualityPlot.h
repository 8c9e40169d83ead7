#pragma once
// The angle-distortion histogram of one or more spherical maps (the paper's
// Figure 7 d, h) as a plot::Figure, one panel per map.
#include <string>
#include <utility>
#include <vector>

#include "mapping/MapQuality.h"
#include "plot/Figure.h"

namespace hepatica {

/// Each entry: panel title (e.g. "source") and the map's quality; the panel
/// shows histogramCounts over histogramEdges (sphere − surface angle per
/// corner, degrees) with the mean and sd of |difference| in its title.
plot::Figure angleDistortionFigure(const std::vector<std::pair<std::string, MapQuality>>& maps);

} // namespace hepatica
