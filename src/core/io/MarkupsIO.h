#pragma once
// Reading and writing markups: Slicer's .mrk.json (markups-schema-v1.0.3;
// Fiducial, Curve, ClosedCurve, Plane; LPS or RAS files) and a simple CSV
// (header "label,x,y,z" with an optional ",status" column; LPS mm).
//
// Display properties in a .mrk.json ("display" object) cannot go into a
// display node without a scene, so readMarkups() keeps that object, as JSON
// text, in the node attribute kDisplayAttribute; applyStoredDisplay() copies
// it onto a display node once the node is in a scene. writeMarkups() writes
// the node's display node when it has one, else that attribute.
// The node's other attributes go into an "attributes" object of string
// values beside "display" (an extension; Slicer ignores unknown keys).
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "io/IOCommon.h"

namespace hepatica {
class MarkupsNode;
class MarkupsDisplayNode;
}

namespace hepatica::io {

inline constexpr const char* kDisplayAttribute = "markups.display";
inline constexpr const char* kMarkupsSchema =
    "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
    "markups-schema-v1.0.3.json#";

/// One node per markup in the file (CSV: one point list named after the file).
std::vector<vtkSmartPointer<MarkupsNode>> readMarkups(const std::string& path);

/// .mrk.json (any number of nodes, coordinateSystem LPS) or .csv (exactly one node).
void writeMarkups(const std::vector<MarkupsNode*>& nodes, const std::string& path, const WriteOptions& options = {});
void writeMarkups(const std::vector<vtkSmartPointer<MarkupsNode>>& nodes, const std::string& path,
                  const WriteOptions& options = {});

/// Applies the display settings a .mrk.json carried (colour, selected
/// colour, opacity, visibility, glyph size, label visibility).
void applyStoredDisplay(const MarkupsNode& node, MarkupsDisplayNode& display);

} // namespace hepatica::io
