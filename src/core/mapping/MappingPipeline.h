#pragma once
// The steps the CLI (and the Spherical Mapping module) run around the
// algorithms: reading a mesh and landmark files, snapping and matching
// landmarks, sphere meshes with quality arrays, JSON reports.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <vtkSmartPointer.h>

#include "mapping/MapQuality.h"
#include "mapping/MappingLandmarks.h"
#include "mapping/TriMesh.h"

class vtkPolyData;

namespace hepatica {

struct MappingMesh {
  std::string path;
  TriMesh mesh;
  TriMeshConversion conversion;      // empty changes: same vertices/triangles, same order as the file
  vtkSmartPointer<vtkPolyData> input; // as read (LPS mm), for its point arrays
};

/// Reads any mesh format of io::readModel and converts it for the solvers.
MappingMesh readMappingMesh(const std::string& path);

/// readMappingMesh for the map/register commands: a mesh whose only defects
/// are local (zero-area or duplicate triangles) goes through the surface
/// repair first, and each fix is listed in conversion.changes as
/// "repaired: ..." (so the input's vertex order no longer holds). A mesh that
/// is not one closed genus-0 piece (several components, holes, handles,
/// non-manifold edges) is refused with std::invalid_argument "<path>: <defect>;
/// ... hepatica-cli surface --repair": repairing it would change its shape.
MappingMesh readPreparedMappingMesh(const std::string& path);

/// The defined control points of every markups node in the file.
LabeledPoints readLandmarkFile(const std::string& path);

/// Writes labelled points (e.g. landmark positions on a sphere) as one point list.
void writeLandmarkFile(const std::string& path, const std::string& name, const std::vector<std::string>& labels,
                       const Matrix3Xr& points);

/// The sphere as a mesh with the input's connectivity, per-face arrays
/// "AngleDistortion" (mean |difference| of its corners, degrees) and
/// "AreaLogRatio", and (when the mesh needed no repair) the input's point arrays.
vtkSmartPointer<vtkPolyData> sphereMesh(const MappingMesh& m, const Matrix3Xr& sphere, const MapQuality& q);

/// Report keys: vertices, faces, angle_distortion_mean_deg, angle_distortion_sd_deg,
/// angle_distortion_max_deg, area_distortion_mean, flipped_triangles, histogram.
nlohmann::json qualityJson(const TriMesh& mesh, const MapQuality& q);

struct FlashResult;
/// FLASH's landmarks not met, for a report: [{label, distance (chord on the
/// unit sphere), mean_edges}] (empty when every landmark is met).
nlohmann::json unmetJson(const FlashResult& f, const std::vector<std::string>& labels);

/// The labels of the landmarks FLASH left out to meet the others
/// (FlashResult::leftOutLandmarks; empty when none).
nlohmann::json leftOutJson(const FlashResult& f, const std::vector<std::string>& labels);

/// Snaps `points` to vertices, appending snapping warnings to `warnings`.
std::vector<int> landmarkVertices(const TriMesh& mesh, const Matrix3Xr& points, const std::vector<std::string>& labels,
                                  std::vector<std::string>& warnings);

} // namespace hepatica
