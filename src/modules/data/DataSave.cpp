// DataLogic::saveNode: the writer of src/core/io matching the node's kind
// (each writer picks the format from the extension).
#include "DataLogic.h"

#include <stdexcept>

#include "io/IOCommon.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica {

void DataLogic::saveNode(const Node* node, const std::string& path) {
  if (!node) throw std::invalid_argument("saveNode: no node");
  Node* n = const_cast<Node*>(node); // SafeDownCast takes non-const
  if (auto* v = VolumeNode::SafeDownCast(n)) return io::writeVolume(*v, path);
  if (auto* s = SegmentationNode::SafeDownCast(n)) return io::writeSegmentation(*s, path);
  if (auto* m = ModelNode::SafeDownCast(n)) return io::writeModel(*m, path);
  if (auto* k = MarkupsNode::SafeDownCast(n)) return io::writeMarkups(std::vector<MarkupsNode*>{k}, path);
  throw io::IOError(path, "nodes of kind " + node->kind() + " cannot be saved to a file");
}

} // namespace hepatica
