#pragma once
// How a dragged control point follows the mouse. Views call the mover with
// the point under the mouse in world LPS (slice views: on the plane; the 3D
// view: on the picked surface); a mover that returns true has placed the
// point itself (e.g. the Landmarks module snaps landmarks to their model's
// surface), otherwise the view puts the point there, in the node's
// coordinates. The view holds the drag's undo step open around the calls.
#include <functional>
#include <string>

#include "scene/ImageGeometry.h"

namespace hepatica {

class MarkupsNode;

using PointMover = std::function<bool(MarkupsNode* node, int index, const Vec3& world, const std::string& view)>;

} // namespace hepatica
