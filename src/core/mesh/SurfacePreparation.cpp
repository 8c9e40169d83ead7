#include "mesh/SurfacePreparation.h"

#include <chrono>

#include <vector>

#include <nlohmann/json.hpp>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

namespace hepatica {

namespace {

std::string joined(const std::vector<std::string>& parts) {
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : "; ") + p;
  return s;
}

/// Without repair the input must already be one closed, outward genus-0 piece.
void requireClean(vtkPolyData* input, SurfacePreparationResult& r) {
  r.defects = findSurfaceDefects(input, true);
  const auto defects = r.defects.list();
  if (!defects.empty())
    throw std::invalid_argument("the surface is not a closed, outward-oriented genus-0 2-manifold: " + joined(defects) +
                                "; repair it first");
}

/// The mesh without the points no triangle uses, the others in their order
/// (with their point data).
vtkSmartPointer<vtkPolyData> withoutUnusedPoints(vtkPolyData* input) {
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<vtkIdType> newId(size_t(n), -1);
  vtkIdType npts = 0;
  const vtkIdType* ids = nullptr;
  vtkCellArray* polys = input->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
    for (vtkIdType k = 0; k < npts; ++k) newId[size_t(ids[k])] = 0;
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  out->GetPointData()->CopyAllocate(input->GetPointData());
  for (vtkIdType i = 0; i < n; ++i) {
    if (newId[size_t(i)] < 0) continue;
    newId[size_t(i)] = points->InsertNextPoint(input->GetPoint(i));
    out->GetPointData()->CopyData(input->GetPointData(), i, newId[size_t(i)]);
  }
  vtkNew<vtkCellArray> cells;
  std::vector<vtkIdType> cell;
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids);) {
    cell.assign(ids, ids + npts);
    for (vtkIdType& id : cell) id = newId[size_t(id)];
    cells->InsertNextCell(npts, cell.data());
  }
  out->SetPoints(points);
  out->SetPolys(cells);
  out->GetCellData()->ShallowCopy(input->GetCellData());
  return out;
}

} // namespace

SurfacePreparationOptions surfacePreparationOptions(bool repair, const MeshRepairOptions& repairOptions,
                                                    int smoothingIterations, int targetVertices,
                                                    double targetEdgeLength) {
  SurfacePreparationOptions o;
  o.repair = repair;
  o.repairOptions = repairOptions;
  o.smoothingIterations = smoothingIterations;
  o.remesh = targetVertices > 0 || targetEdgeLength > 0;
  o.remeshOptions.targetVertices = targetVertices > 0 ? targetVertices : 12000;
  o.remeshOptions.targetEdgeLength = targetEdgeLength;
  return o;
}

SurfacePreparationResult prepareSurface(vtkPolyData* input, const SurfacePreparationOptions& options,
                                        Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!input || input->GetNumberOfPolys() == 0) throw std::invalid_argument("the input has no faces");
  SurfacePreparationResult r;
  vtkSmartPointer<vtkPolyData> mesh = input;
  const double repairEnd = options.remesh ? 0.4 : 0.8;
  if (options.repair) {
    Progress sub = progress.sub(0.0, repairEnd);
    MeshRepairResult repaired = repairMesh(input, options.repairOptions, sub);
    mesh = repaired.mesh;
    r.repair = repaired.report;
    r.repaired = true;
  } else {
    progress.report(0.0, "checking the surface");
    requireClean(input, r);
    // Harmless, but the remesher carries them through, and the mapping would
    // then have to clean the mesh and lose its vertex order.
    if (r.defects.unusedVertices > 0) mesh = withoutUnusedPoints(input);
  }
  if (options.smoothingIterations > 0) {
    Progress sub = progress.sub(repairEnd, repairEnd + 0.1);
    SmoothingOptions s = options.smoothing;
    s.iterations = options.smoothingIterations;
    mesh = smoothSurface(mesh, s, &r.smoothing, sub);
    r.smoothed = true;
  }
  if (options.remesh) {
    Progress sub = progress.sub(repairEnd + 0.1, 1.0);
    mesh = remeshIsotropic(mesh, options.remeshOptions, &r.remesh, sub);
    r.remeshed = true;
  }
  r.mesh = mesh;
  r.topology = analyzeTopology(mesh);
  const TriangleSoup soup = soupFromPolyData(mesh);
  r.volume = signedVolume(soup);
  r.area = surfaceArea(soup);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.report(1.0, "surface ready");
  return r;
}

namespace {

/// Null unless the output was rebuilt or cut (then it is not the input's surface).
nlohmann::json distanceJson(const MeshRepairReport& r) {
  if (!r.volumetricRebuild && r.handleLoopLengths.empty()) return nullptr;
  const SurfaceDistance& d = r.distanceToInput;
  return {{"mean_output_to_input", d.meanAtoB}, {"max_output_to_input", d.maxAtoB},
          {"mean_input_to_output", d.meanBtoA}, {"max_input_to_output", d.maxBtoA},
          {"hausdorff", d.hausdorff()}};
}

nlohmann::json rebuildJson(const MeshRepairReport& r) {
  if (!r.volumetricRebuild) return nullptr;
  const VolumetricRebuildReport& v = r.rebuild;
  return {{"voxel_size", v.voxelSize},
          {"grid", v.dims},
          {"inside_voxels", v.insideVoxels},
          {"pieces", v.pieces},
          {"dropped_voxels", v.droppedVoxels},
          {"filled_cavity_voxels", v.filledCavityVoxels},
          {"closed_voxels", v.closedVoxels},
          {"volume_before", r.volumeBeforeRebuild},
          {"volume_after", r.volume},
          {"volume_change", r.volumeBeforeRebuild > 0 ? r.volume / r.volumeBeforeRebuild - 1 : 0.0}};
}

} // namespace

nlohmann::json toJson(const MeshRepairReport& r) {
  return {{"input_vertices", r.inputVertices},
          {"input_faces", r.inputFaces},
          {"merged_vertices", r.mergedVertices},
          {"degenerate_faces", r.degenerateFaces},
          {"duplicate_faces", r.duplicateFaces},
          {"isolated_vertices", r.isolatedVertices},
          {"reoriented_faces", r.reorientedFaces},
          {"non_manifold_vertices", r.nonManifoldVertices},
          {"stitched_edges", r.stitchedEdges},
          {"components_before", r.componentsBefore},
          {"components_after", r.componentsAfter},
          {"faces_dropped_with_components", r.facesDroppedWithComponents},
          {"area_dropped_with_components", r.areaDroppedWithComponents},
          {"self_intersections_found", r.selfIntersectionsFound},
          {"self_intersections_remaining", r.selfIntersectionsRemaining},
          {"faces_removed_around_defects", r.facesRemovedAroundDefects},
          {"pleat_faces_found", r.pleatFacesFound},
          {"cleanup_rounds", r.cleanupRounds},
          {"area_loss_of_cut", r.areaLossOfCut},
          {"volumetric_rebuild", r.volumetricRebuild},
          {"rebuilt_volumetrically", r.volumetricRebuild},
          {"voxel_size", r.voxelSize},
          {"handles_cut", r.handleLoopLengths.size()},
          {"handle_loop_lengths", r.handleLoopLengths},
          {"refused_handle_loop_length", r.refusedHandleLoopLength},
          {"holes_found", r.holesFound},
          {"holes_closed", r.holesClosed},
          {"hole_faces_added", r.holeFacesAdded},
          {"holes_fairing_failed", r.holesFairingFailed},
          {"orientation_reversed", r.orientationReversed},
          {"genus", r.genus},
          {"euler_characteristic", r.eulerCharacteristic},
          {"closed", r.closed},
          {"fixes", r.fixes()},
          {"distance_to_input", distanceJson(r)},
          {"rebuild", rebuildJson(r)},
          {"notes", r.notes},
          {"seconds", r.seconds}};
}

nlohmann::json toJson(const SurfacePreparationResult& r) {
  nlohmann::json j = {{"repaired", r.repaired},
                      {"smoothed", r.smoothed},
                      {"remeshed", r.remeshed},
                      {"vertices", r.topology.vertices},
                      {"faces", r.topology.faces},
                      {"components", r.topology.components},
                      {"genus", r.topology.genus()},
                      {"euler_characteristic", r.topology.eulerCharacteristic},
                      {"closed", r.topology.closed()},
                      {"volume", r.volume},
                      {"area", r.area},
                      {"seconds", r.seconds}};
  if (r.repaired) j["repair"] = toJson(r.repair);
  if (r.smoothed)
    j["smoothing"] = {{"iterations", r.smoothing.iterations},
                      {"volume_before", r.smoothing.volumeBefore},
                      {"volume_after", r.smoothing.volumeAfter},
                      {"filter_volume_change", r.smoothing.filterVolumeChange}};
  if (r.remeshed)
    j["remesh"] = {{"target_vertices", r.remesh.targetVertices},
                   {"edge_length", r.remesh.edgeLength},
                   {"vertices", r.remesh.vertices},
                   {"attempts", r.remesh.attempts},
                   {"within_tolerance", r.remesh.withinTolerance},
                   {"volume_before", r.remesh.volumeBefore},
                   {"volume_after", r.remesh.volumeAfter},
                   {"seconds", r.remesh.seconds}};
  return j;
}

} // namespace hepatica
