#include "mapping/MapQualityPlot.h"

#include <cstdio>
#include <stdexcept>

namespace hepatica {

plot::Figure angleDistortionFigure(const std::vector<std::pair<std::string, MapQuality>>& maps) {
  plot::Figure f;
  f.title = "Angle distortion of the spherical map";
  f.columns = int(maps.size());
  f.panelWidth = 460;
  for (size_t i = 0; i < maps.size(); ++i) {
    const MapQuality& q = maps[i].second;
    if (q.histogramCounts.empty())
      throw std::invalid_argument("map '" + maps[i].first + "' has no angle histogram");
    char stats[128];
    std::snprintf(stats, sizeof stats, "mean %.2f° (sd %.2f°), %d flipped", q.angleDistortionMean,
                  q.angleDistortionSd, q.flippedTriangles);
    plot::Panel p;
    p.title = maps[i].first.empty() ? std::string(stats) : maps[i].first + ": " + stats;
    p.xLabel = "angle difference, sphere − surface [°]";
    p.yLabel = "corners";
    p.xMin = q.histogramEdges.front();
    p.xMax = q.histogramEdges.back();
    plot::Histogram h;
    h.edges = q.histogramEdges;
    h.counts.assign(q.histogramCounts.begin(), q.histogramCounts.end());
    h.color = plot::paletteColor(int(i));
    p.histograms.push_back(h);
    f.panels.push_back(p);
  }
  return f;
}

} // namespace hepatica
