#pragma once
// Notches of a ridge traced on a surface (AnteriorRidge.h): how deep each
// ridge vertex lies behind the chord between the ridge points `window` mm
// before and after it along the ridge, measured against the vertex's outward
// normal (docs/landmarks.md "Session 8: ridge and notch rules"). Positive
// where the edge is indented into the liver (the umbilical notch between the
// lobes, the gallbladder's notch), negative on a bulge. The ends, where the
// window leaves the ridge, get the chord to the end point.
#include <vector>

#include <Eigen/Dense>

class vtkPolyData;

namespace hepatica {

/// One value per entry of `path` (mm). `arc`: mm along the path at each
/// vertex; `normals`: outward unit vertex normals of the surface (n x 3).
std::vector<double> ridgeIndentation(vtkPolyData* surface, const Eigen::MatrixX3d& normals, const std::vector<int>& path,
                                     const std::vector<double>& arc, double window);

} // namespace hepatica
