#pragma once
// Segmentation nodes for the planning modules' tests (Resection and
// Resection Projection): one layer of labels, segment k named names[k]
// with label value k + 1, shown in the views.
#include <string>
#include <vector>

#include "resection/LiverGrid.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"

namespace hepatica::test {

inline SegmentationNode* addLabelSegmentation(Scene* scene, const std::string& name, const PlacedMask& labels,
                                              const std::vector<std::string>& names, const std::vector<Color>& colours = {}) {
  auto* node = scene->addNew<SegmentationNode>(name);
  std::vector<Segment> segments;
  for (size_t k = 0; k < names.size(); ++k) {
    Segment s;
    s.id = s.name = names[k];
    s.labelValue = int(k + 1);
    if (k < colours.size()) s.color = colours[k];
    segments.push_back(s);
  }
  node->setContent({imageFromMask(labels.mask)}, segments, labels.geometry);
  node->ensureDisplayNode();
  return node;
}

} // namespace hepatica::test
