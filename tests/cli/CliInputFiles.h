#pragma once
// Input files the CLI tests hand to hepatica-cli: a mesh written through the
// application's own model writer (so the CLI reads what the app would save).
#include <filesystem>
#include <string>

#include <vtkNew.h>
#include <vtkPolyData.h>

#include "io/ModelIO.h"
#include "mapping/TriMesh.h"
#include "scene/ModelNode.h"

namespace hepatica::test {

/// Writes `mesh` to `path` (format by extension) and returns the path.
inline std::string writeMeshFile(vtkPolyData* mesh, const std::filesystem::path& path) {
  vtkNew<ModelNode> model;
  model->setPolyData(mesh);
  io::writeModel(*model, path.string());
  return path.string();
}

inline std::string writeMeshFile(const TriMesh& mesh, const std::filesystem::path& path) {
  return writeMeshFile(toPolyData(mesh), path);
}

} // namespace hepatica::test
