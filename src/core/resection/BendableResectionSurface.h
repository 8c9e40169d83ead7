#pragma once
// A resection surface the user bends: a small grid of handles that starts
// flat on a plane through the liver; the surface is the thin-plate spline
// through the handles (ResectionSurface::throughPoints), so dragging one
// handle bends it smoothly and a flat grid is exactly the plane. For the
// views it is drawn as a triangle mesh clipped to the liver's bounding box.
#include <array>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "resection/VirtualResection.h"

namespace hepatica {

/// xmin, xmax, ymin, ymax, zmin, zmax (LPS mm), as vtkPolyData::GetBounds.
using Bounds = std::array<double, 6>;

/// `n` × `n` handles (row-major, rows along the plane's v axis) on `plane`,
/// spread over the liver's outline projected onto it (its extent along the
/// plane's u and v axes, 10 % in from each side so the outer handles lie
/// over the liver). Throws std::invalid_argument for n < 2 or no vertices.
std::vector<Vec3> handleGridOnPlane(const Plane& plane, const TriMesh& liver, int n);

/// The surface sampled on a `resolution` × `resolution` grid over the
/// bounding box's shadow on the surface's plane, triangulated and clipped to
/// the box grown by `marginMM`; point normals for shading.
vtkSmartPointer<vtkPolyData> resectionSurfaceMesh(const ResectionSurface& surface, const Bounds& box, int resolution = 48,
                                                  double marginMM = 2.0);

} // namespace hepatica
