#pragma once
// A coarser triangulation of a mesh mapped onto the unit sphere, for solving
// a problem on the sphere at a fraction of the unknowns and carrying the
// answer back (FLASH's coarse-to-fine repair, docs/mapping.md "Session 8"):
// an even spread of the mesh's own vertices (no two within a few rings of
// each other, some vertices always kept), triangulated by their spherical
// Delaunay triangulation - the convex hull of points on the sphere, which is
// a closed genus-0 triangulation whose triangles never overlap on the sphere,
// whatever the mesh's map looks like between the kept vertices.
#include <vector>

#include "mapping/TriMesh.h"

namespace hepatica {

/// Vertices of the mesh, `required` first (all of them, in order), then the
/// others in index order, each kept when no kept vertex lies within `rings`
/// edges of it. The smallest `rings` >= 1 that keeps at most `target`
/// vertices is used (`ringsUsed`, when given, says which).
std::vector<int> spreadVertices(const Faces& F, int vertexCount, const std::vector<int>& required, int target,
                                int* ringsUsed = nullptr);

/// Spherical Delaunay triangulation of unit vectors (one per row): the faces
/// of their convex hull, indices into the rows, counter-clockwise seen from
/// outside when `orientation` > 0, clockwise when < 0. Throws
/// std::runtime_error when a point is not a corner of the hull (repeated,
/// or too close to others for double precision to see it outside them).
Faces sphericalDelaunay(const Matrix3Xr& points, double orientation);

} // namespace hepatica
