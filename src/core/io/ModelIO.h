#pragma once
// Reading and writing surface meshes: VTK legacy (.vtk; polydata, or an
// unstructured grid whose outer surface is taken), VTK XML (.vtp), STL, OBJ
// and PLY. Slicer's "SPACE=RAS" marker converts RAS to LPS on reading; the
// writers mark files SPACE=LPS where the format has a header or comment.
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "io/IOCommon.h"

class vtkPolyData;

namespace hepatica {
class ModelNode;
}

namespace hepatica::io {

/// The node's name is the file stem. Rejects empty meshes and NaN/inf points.
vtkSmartPointer<ModelNode> readModel(const std::string& path);
/// .vtk/.vtp keep every point/cell array; .stl/.obj/.ply keep the geometry
/// (PLY also colours, OBJ also normals and texture coordinates).
void writeModel(const ModelNode& model, const std::string& path, const WriteOptions& options = {});

const std::vector<std::string>& modelExtensions();

namespace detail {
/// The mesh reader behind readModel (also used by the fuzz targets).
vtkSmartPointer<vtkPolyData> readPolyData(const std::string& path);
} // namespace detail

} // namespace hepatica::io
