#include "mapping/MappingPipeline.h"

#include <nlohmann/json.hpp>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "mapping/FlashMap.h"
#include "mesh/MeshRepair.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"

namespace hepatica {

MappingMesh readMappingMesh(const std::string& path) {
  MappingMesh m;
  m.path = path;
  auto model = io::readModel(path);
  m.input = model->polyData();
  m.mesh = fromPolyData(m.input, &m.conversion);
  return m;
}

namespace {
bool hasLocalDefects(const SurfaceDefects& d) { return d.zeroAreaFaces > 0 || d.duplicateFaces > 0; }
} // namespace

MappingMesh readPreparedMappingMesh(const std::string& path) {
  MappingMesh m;
  m.path = path;
  auto model = io::readModel(path);
  m.input = model->polyData();
  if (!m.input || m.input->GetNumberOfCells() == 0) throw std::invalid_argument(path + ": mesh has no triangles");
  const SurfaceDefects defects = findSurfaceDefects(m.input, false);
  std::vector<std::string> repairs;
  vtkSmartPointer<vtkPolyData> poly = m.input;
  if (hasLocalDefects(defects)) {
    MeshRepairOptions o;
    o.keepLargestComponent = false; // dropping pieces or filling holes changes the shape: refused below instead
    o.fillHoles = false;
    o.removeSelfIntersections = false;
    o.requireGenusZero = false;
    MeshRepairResult r = repairMesh(m.input, o);
    poly = r.mesh;
    for (const auto& fix : r.report.fixes()) repairs.push_back("repaired: " + fix);
  }
  m.mesh = fromPolyData(poly, &m.conversion);
  m.conversion.changes.insert(m.conversion.changes.begin(), repairs.begin(), repairs.end());
  requireGenusZero(m.mesh, path);
  return m;
}

LabeledPoints readLandmarkFile(const std::string& path) {
  const auto nodes = io::readMarkups(path);
  std::vector<const MarkupsNode*> raw;
  for (const auto& n : nodes) raw.push_back(n.GetPointer());
  return labeledPoints(raw);
}

void writeLandmarkFile(const std::string& path, const std::string& name, const std::vector<std::string>& labels,
                       const Matrix3Xr& points) {
  auto node = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
  node->setName(name);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    node->addPoint(Vec3{points(i, 0), points(i, 1), points(i, 2)}, size_t(i) < labels.size() ? labels[size_t(i)] : std::string());
  io::writeMarkups(std::vector<MarkupsNode*>{node.GetPointer()}, path);
}

vtkSmartPointer<vtkPolyData> sphereMesh(const MappingMesh& m, const Matrix3Xr& sphere, const MapQuality& q) {
  auto poly = toPolyData(sphere, m.mesh.F);
  if (!m.conversion.repaired() && m.input) poly->GetPointData()->ShallowCopy(m.input->GetPointData());
  auto angle = vtkSmartPointer<vtkDoubleArray>::New();
  angle->SetName("AngleDistortion");
  angle->SetNumberOfTuples(m.mesh.F.rows());
  auto area = vtkSmartPointer<vtkDoubleArray>::New();
  area->SetName("AreaLogRatio");
  area->SetNumberOfTuples(m.mesh.F.rows());
  for (Eigen::Index f = 0; f < m.mesh.F.rows(); ++f) {
    angle->SetValue(f, q.angleDifference.segment<3>(3 * f).cwiseAbs().mean());
    area->SetValue(f, q.areaLogRatio[f]);
  }
  poly->GetCellData()->AddArray(angle);
  poly->GetCellData()->AddArray(area);
  return poly;
}

nlohmann::json qualityJson(const TriMesh& mesh, const MapQuality& q) {
  nlohmann::json j;
  j["vertices"] = mesh.vertexCount();
  j["faces"] = mesh.faceCount();
  j["angle_distortion_mean_deg"] = q.angleDistortionMean;
  j["angle_distortion_sd_deg"] = q.angleDistortionSd;
  j["angle_distortion_max_deg"] = q.angleDistortionMax;
  j["area_distortion_mean"] = q.areaDistortionMean;
  j["flipped_triangles"] = q.flippedTriangles;
  j["angle_histogram"] = {{"edges_deg", q.histogramEdges}, {"counts", q.histogramCounts},
                          {"quantity", "sphere angle - surface angle per corner"}};
  return j;
}

nlohmann::json unmetJson(const FlashResult& f, const std::vector<std::string>& labels) {
  nlohmann::json j = nlohmann::json::array();
  for (const UnmetLandmark& u : f.unmetLandmarks)
    j.push_back({{"label", size_t(u.index) < labels.size() ? labels[size_t(u.index)] : std::to_string(u.index + 1)},
                 {"distance", u.distance},
                 {"mean_edges", u.distance / f.after.meanEdgeLength}});
  return j;
}

nlohmann::json leftOutJson(const FlashResult& f, const std::vector<std::string>& labels) {
  nlohmann::json j = nlohmann::json::array();
  for (int i : f.leftOutLandmarks) j.push_back(size_t(i) < labels.size() ? labels[size_t(i)] : std::to_string(i + 1));
  return j;
}

std::vector<int> landmarkVertices(const TriMesh& mesh, const Matrix3Xr& points, const std::vector<std::string>& labels,
                                  std::vector<std::string>& warnings) {
  SnappedLandmarks s = snapToVertices(mesh, points, labels);
  warnings.insert(warnings.end(), s.warnings.begin(), s.warnings.end());
  return s.vertices;
}

} // namespace hepatica
