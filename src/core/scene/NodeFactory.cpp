#include "scene/NodeFactory.h"

#include <functional>
#include <map>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/TransformNode.h"
#include "scene/VolumeNode.h"

namespace hepatica {

namespace {
template <class T> vtkSmartPointer<Node> make() { return vtkSmartPointer<T>::New(); }

const std::map<std::string, std::function<vtkSmartPointer<Node>()>>& registry() {
  static const std::map<std::string, std::function<vtkSmartPointer<Node>()>> r = {
      {"Volume", make<VolumeNode>},
      {"Segmentation", make<SegmentationNode>},
      {"Model", make<ModelNode>},
      {"Markups", make<MarkupsNode>},
      {"Transform", make<TransformNode>},
      {"VolumeDisplay", make<VolumeDisplayNode>},
      {"ModelDisplay", make<ModelDisplayNode>},
      {"SegmentationDisplay", make<SegmentationDisplayNode>},
      {"MarkupsDisplay", make<MarkupsDisplayNode>},
  };
  return r;
}
} // namespace

vtkSmartPointer<Node> createNodeOfKind(const std::string& kind) {
  auto it = registry().find(kind);
  return it == registry().end() ? nullptr : it->second();
}

std::vector<std::string> knownNodeKinds() {
  std::vector<std::string> out;
  for (auto& [k, f] : registry()) out.push_back(k);
  return out;
}

} // namespace hepatica
