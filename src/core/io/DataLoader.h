#pragma once
// Opening any supported file as scene nodes, as File > Open and the
// command line do: the reader is chosen by detectFileKind().
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "util/Progress.h"

namespace hepatica {
class Node;
class Scene;
}

namespace hepatica::io {

/// Reads a volume, DICOM folder, segmentation, mesh or markups file into new
/// nodes that are not in any scene (safe on a worker thread). A volume file
/// whose name contains "seg", "label" or "mask" is read as a labelmap
/// segmentation (each label a segment). Scene bundles are loaded with
/// loadScene() instead. Throws IOError.
std::vector<vtkSmartPointer<Node>> loadDataFile(const std::string& path, Progress& progress = noProgress());

/// Adds loaded nodes to the scene with display nodes and sensible defaults:
/// CT window/level, segment colours, a segmentation on the grid of a volume
/// already in the scene references it ("segmentationOf").
void addLoadedNodes(Scene& scene, const std::vector<vtkSmartPointer<Node>>& nodes);

} // namespace hepatica::io
