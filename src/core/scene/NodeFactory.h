#pragma once
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

namespace hepatica {

class Node;

/// A new node of the given kind ("Volume", "ModelDisplay", ...), or nullptr
/// when the kind is unknown. Used when loading scene files.
vtkSmartPointer<Node> createNodeOfKind(const std::string& kind);
/// Every kind createNodeOfKind() knows.
std::vector<std::string> knownNodeKinds();

} // namespace hepatica
