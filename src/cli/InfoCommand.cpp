// hepatica-cli info PATH [--json]: what a file holds.
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <vtkDataArray.h>
#include <vtkMassProperties.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkTriangleFilter.h>

#include "CliSupport.h"
#include "io/IOCommon.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SceneBundle.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "mesh/MeshTopology.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica::cli {

namespace {

nlohmann::json geometryJson(const ImageGeometry& g, const int dims[3]) {
  return {{"dimensions", {dims[0], dims[1], dims[2]}},
          {"spacing", g.spacing},
          {"origin", g.origin},
          {"direction", g.direction}};
}

nlohmann::json describeVolume(const VolumeNode& v) {
  int dims[3];
  v.imageData()->GetDimensions(dims);
  nlohmann::json j = geometryJson(v.geometry(), dims);
  j["kind"] = "volume";
  j["scalarType"] = v.imageData()->GetScalarTypeAsString();
  j["components"] = v.imageData()->GetNumberOfScalarComponents();
  double range[2] = {0, 0};
  if (auto* s = v.imageData()->GetPointData()->GetScalars()) s->GetRange(range);
  j["range"] = {range[0], range[1]};
  return j;
}

nlohmann::json describeSegmentation(const SegmentationNode& s) {
  int dims[3];
  s.dimensions(dims);
  nlohmann::json j = geometryJson(s.geometry(), dims);
  j["kind"] = "segmentation";
  j["layers"] = s.layerCount();
  j["segments"] = nlohmann::json::array();
  for (const Segment& seg : s.segments())
    j["segments"].push_back({{"id", seg.id}, {"name", seg.name}, {"color", seg.color},
                             {"labelValue", seg.labelValue}, {"layer", seg.layer},
                             {"voxels", s.voxelCount(seg.id)}, {"volume_ml", s.volumeML(seg.id)}});
  return j;
}

nlohmann::json arrayNames(vtkFieldData* data) {
  nlohmann::json names = nlohmann::json::array();
  for (int i = 0; i < data->GetNumberOfArrays(); ++i)
    if (const char* n = data->GetArrayName(i)) names.push_back(n);
  return names;
}

nlohmann::json describeModel(const ModelNode& m) {
  vtkPolyData* mesh = m.polyData();
  MeshTopology t = analyzeTopology(mesh);
  double b[6];
  mesh->GetBounds(b);
  nlohmann::json j = {{"kind", "model"},
                      {"points", mesh->GetNumberOfPoints()},
                      {"cells", mesh->GetNumberOfCells()},
                      {"triangles", t.faces},
                      {"bounds", {b[0], b[1], b[2], b[3], b[4], b[5]}},
                      {"components", t.components},
                      {"boundaryEdges", t.boundaryEdges},
                      {"nonManifoldEdges", t.nonManifoldEdges},
                      {"eulerCharacteristic", t.eulerCharacteristic},
                      {"closed", t.closed()},
                      {"pointArrays", arrayNames(mesh->GetPointData())},
                      {"cellArrays", arrayNames(mesh->GetCellData())}};
  if (t.closed()) {
    j["genus"] = t.genus();
    vtkNew<vtkTriangleFilter> tri;
    tri->SetInputData(mesh);
    vtkNew<vtkMassProperties> mass;
    mass->SetInputConnection(tri->GetOutputPort());
    mass->Update();
    j["area_mm2"] = mass->GetSurfaceArea();
    j["volume_ml"] = mass->GetVolume() / 1000.0;
  }
  return j;
}

nlohmann::json describeMarkups(const MarkupsNode& m) {
  nlohmann::json labels = nlohmann::json::array();
  for (const ControlPoint& p : m.points()) labels.push_back(p.label);
  return {{"kind", "markups"}, {"name", m.name()}, {"type", MarkupsNode::typeName(m.type())},
          {"points", m.pointCount()}, {"labels", labels}};
}

nlohmann::json describe(const std::string& path) {
  switch (io::detectFileKind(path)) {
  case io::FileKind::Volume: return describeVolume(*io::readVolume(path));
  case io::FileKind::DicomDirectory: {
    nlohmann::json j = describeVolume(*io::readVolume(path));
    j["series"] = nlohmann::json::array();
    for (const auto& s : io::listDicomSeries(path))
      j["series"].push_back({{"uid", s.uid}, {"description", s.description}, {"slices", s.sliceCount}});
    return j;
  }
  case io::FileKind::Segmentation: return describeSegmentation(*io::readSegmentation(path));
  case io::FileKind::Model: return describeModel(*io::readModel(path));
  case io::FileKind::Markups: {
    nlohmann::json j = {{"kind", "markups"}, {"markups", nlohmann::json::array()}};
    for (auto& m : io::readMarkups(path)) j["markups"].push_back(describeMarkups(*m));
    return j;
  }
  case io::FileKind::SceneBundle: {
    vtkNew<Scene> scene;
    io::loadScene(*scene, path, noProgress());
    nlohmann::json j = {{"kind", "scene"}, {"layout", scene->layout()}, {"nodes", nlohmann::json::array()}};
    for (Node* n : scene->nodes()) j["nodes"].push_back({{"id", n->id()}, {"kind", n->kind()}, {"name", n->name()}});
    return j;
  }
  case io::FileKind::Unknown: break;
  }
  throw io::IOError(path, "unsupported file type (supported: volumes .nii .nii.gz .nrrd .nhdr .mha .mhd, DICOM "
                          "folders, .seg.nrrd, meshes .vtk .vtp .stl .obj .ply, markups .mrk.json .csv, scenes)");
}

void printHuman(const nlohmann::json& j, const std::string& indent = "") {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it->is_array() && !it->empty() && it->front().is_object()) {
      std::cout << indent << it.key() << ":\n";
      for (auto& item : *it) {
        std::cout << indent << "  -\n";
        printHuman(item, indent + "    ");
      }
    } else {
      std::cout << indent << it.key() << ": " << (it->is_string() ? it->get<std::string>() : it->dump()) << "\n";
    }
  }
}

} // namespace

void addInfoCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("info", "Describe a volume, segmentation, mesh, markups file or scene");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("path", *path, "File or DICOM/scene folder")->required();
  cmd->add_flag("--json", *json, "Print JSON instead of text");
  cmd->callback([=, &exitCode] {
    exitCode = runGuarded("info", [&] {
      nlohmann::json j = describe(*path);
      j["path"] = *path;
      if (*json) std::cout << j.dump(2) << "\n";
      else printHuman(j);
      return int(Success);
    });
  });
}

} // namespace hepatica::cli
