// hepatica-cli surface: a closed genus-0 liver surface for spherical mapping
// from a mesh or a labelmap — repair, optional smoothing, isotropic
// remeshing to N vertices (docs/surface.md).
#include <chrono>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "CliSupport.h"
#include "io/IOCommon.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "mesh/LabelSurface.h"
#include "mesh/SurfacePreparation.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"

namespace hepatica::cli {

namespace {

struct SurfaceArgs {
  std::string input, output, json;
  int vertices = 12000, smooth = 0, labelValue = 0;
  double edgeLength = 0;
  bool repair = false, volumetric = false, quiet = false;
  bool alwaysRebuild = false, cutHandles = false;
  MeshRepairOptions defaults;
  double maxHandleLoop = defaults.maxHandleLoopLength;
  double voxelSize = defaults.voxels.maxVoxelSize;
  double closing = defaults.voxels.closingRadius;
};

bool segmentHasLabel(const Segment& s, int label) {
  auto original = s.tags.find("OriginalLabelValue");
  if (original != s.tags.end()) return original->second == std::to_string(label);
  return s.labelValue == label;
}

/// The union of the segments with the label (all when 0) as one 0/1 mask.
vtkSmartPointer<vtkImageData> labelUnion(const SegmentationNode& node, int label, const std::string& path) {
  vtkSmartPointer<vtkImageData> mask;
  for (const Segment& s : node.segments()) {
    if (label != 0 && !segmentHasLabel(s, label)) continue;
    auto segMask = node.segmentMask(s.id);
    if (!mask) {
      mask = vtkSmartPointer<vtkImageData>::New();
      mask->DeepCopy(segMask); // ORed into below: leave the node's data alone
      continue;
    }
    auto* out = static_cast<std::uint8_t*>(mask->GetScalarPointer());
    const auto* in = static_cast<const std::uint8_t*>(segMask->GetScalarPointer());
    for (vtkIdType i = 0; i < mask->GetNumberOfPoints(); ++i) out[i] |= in[i];
  }
  if (!mask) throw io::IOError(path, label ? "no segment with label " + std::to_string(label) : "no segments");
  return mask;
}

/// Meshes are read as they are; labelmaps and .seg.nrrd become a surface first.
vtkSmartPointer<vtkPolyData> readInput(const SurfaceArgs& a, nlohmann::json& report) {
  const io::FileKind kind = io::detectFileKind(a.input);
  if (kind == io::FileKind::Model) {
    report["input_kind"] = "mesh";
    return io::readModel(a.input)->polyData();
  }
  if (kind != io::FileKind::Volume && kind != io::FileKind::Segmentation) {
    io::detail::requireReadableFile(a.input);
    throw io::IOError(a.input, "neither a mesh (.vtk, .vtp, .stl, .obj, .ply) nor a labelmap (.seg.nrrd, .nii.gz, "
                               ".nrrd, .mha ...)");
  }
  io::SegmentationReadOptions options;
  options.labelValue = a.labelValue;
  auto node = io::readSegmentation(a.input, options);
  if (!node->hasGrid()) throw io::IOError(a.input, "segmentation has no voxel grid");
  const auto start = std::chrono::steady_clock::now();
  auto surface = surfaceFromMask(labelUnion(*node, a.labelValue, a.input), node->geometry());
  if (surface->GetNumberOfPolys() == 0) throw io::IOError(a.input, "the label is empty: no surface");
  report["input_kind"] = "label";
  report["label_value"] = a.labelValue;
  report["label_surface_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return surface;
}

SurfacePreparationOptions preparationOptions(const SurfaceArgs& a) {
  if (a.vertices < 0) throw BadInputError("--vertices must be >= 0 (0 = no remeshing)");
  if (a.vertices > 0 && a.vertices < 100) throw BadInputError("--vertices must be at least 100");
  if (a.edgeLength < 0) throw BadInputError("--edge-length must be > 0");
  if (a.smooth < 0) throw BadInputError("--smooth must be >= 0");
  if (!(a.maxHandleLoop >= 0)) throw BadInputError("--max-handle-loop must be >= 0 (mm)");
  if (!(a.voxelSize > 0)) throw BadInputError("--voxel-size must be > 0 (mm)");
  if (!(a.closing >= 0)) throw BadInputError("--closing must be >= 0 (mm)");
  MeshRepairOptions repair;
  repair.volumetricFallback = a.volumetric;
  repair.alwaysRebuild = a.alwaysRebuild;
  repair.cutHandles = a.cutHandles;
  repair.maxHandleLoopLength = a.maxHandleLoop;
  repair.voxels.maxVoxelSize = a.voxelSize;
  repair.voxels.closingRadius = a.closing;
  return surfacePreparationOptions(a.repair, repair, a.smooth, a.vertices, a.edgeLength);
}

void printSummary(const SurfacePreparationResult& r, const std::string& output) {
  if (r.repaired) {
    const auto fixes = r.repair.fixes();
    std::cout << "repair: " << (fixes.empty() ? "nothing to repair" : "") << "\n";
    for (const auto& f : fixes) std::cout << "  " << f << "\n";
    for (const auto& n : r.repair.notes) std::cout << "  note: " << n << "\n";
  }
  std::cout << "surface: " << r.topology.vertices << " vertices, " << r.topology.faces << " faces, genus "
            << r.topology.genus() << ", Euler characteristic " << r.topology.eulerCharacteristic
            << (r.topology.closed() ? ", closed" : ", open") << ", " << r.seconds << " s\n"
            << "wrote " << output << "\n";
}

int runSurface(const SurfaceArgs& a) {
  const SurfacePreparationOptions options = preparationOptions(a);
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("surface", a.quiet);
  nlohmann::json report = {{"input", a.input}, {"output", a.output}};
  vtkSmartPointer<vtkPolyData> mesh = readInput(a, report);
  SurfacePreparationResult result;
  try {
    result = prepareSurface(mesh, options, progress.progress());
  } catch (const MeshRepairRefused& e) {
    report["refused"] = e.what();
    report["repair"] = toJson(e.report);
    if (!a.json.empty()) writeJson(report, a.json);
    throw BadInputError(a.input + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw BadInputError(a.input + ": " + e.what() + (a.repair ? "" : " (add --repair)"));
  }
  auto model = vtkSmartPointer<ModelNode>::Take(ModelNode::New());
  model->setPolyData(result.mesh);
  io::WriteOptions write;
  write.protectedInputs = {a.input};
  io::writeModel(*model, a.output, write);
  report.update(toJson(result));
  if (finishReport(report, a.json, start)) printSummary(result, a.output);
  return Success;
}

} // namespace

void addSurfaceCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("surface", "Closed genus-0 surface for spherical mapping: repair, smoothing, "
                                            "isotropic remeshing (from a mesh or a labelmap)");
  auto a = std::make_shared<SurfaceArgs>();
  cmd->add_option("--input", a->input, "Mesh (.vtk .vtp .stl .obj .ply) or labelmap (.seg.nrrd .nii.gz .nrrd ...)")
      ->required();
  cmd->add_option("--output", a->output, "Output mesh; the format follows the extension")->required();
  auto* vertices = cmd->add_option("--vertices", a->vertices, "Remesh to about N vertices (0 = keep the resolution)")
                       ->capture_default_str();
  cmd->add_option("--edge-length", a->edgeLength, "Remesh to this target edge length in mm instead")
      ->excludes(vertices);
  cmd->add_flag("--repair", a->repair,
                "Repair defects (duplicates, degenerate faces, pieces, self-intersections, holes, orientation); "
                "without it a defective mesh is refused");
  cmd->add_flag("--volumetric", a->volumetric,
                "With --repair: where cutting out self-intersections would lose over 3 % of the area, rebuild the "
                "surface from a winding-number voxelisation instead of refusing");
  cmd->add_flag("--rebuild", a->alwaysRebuild,
                "With --repair: rebuild from the voxelisation even where cutting out the self-intersections works");
  cmd->add_option("--voxel-size", a->voxelSize, "Largest voxel edge of the rebuild (mm; finer for fine meshes)")
      ->capture_default_str();
  cmd->add_option("--closing", a->closing, "Morphological closing of the rebuild's voxels (cube half-width, mm; 0 = none)")
      ->capture_default_str();
  cmd->add_flag("--cut-handles", a->cutHandles,
                "With --repair: cut each handle whose shortest loop is at most --max-handle-loop long and close both "
                "sides, instead of refusing the surface");
  cmd->add_option("--max-handle-loop", a->maxHandleLoop,
                  "Cut only handles whose shortest loop is at most this long (mm); longer ones are refused")
      ->capture_default_str();
  cmd->add_option("--smooth", a->smooth, "Volume-keeping smoothing iterations (0 = none)")->capture_default_str();
  cmd->add_option("--label-value", a->labelValue, "Labelmap input: the label to use (0 = every nonzero voxel)")
      ->capture_default_str();
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("surface", [&] { return runSurface(*a); }); });
}

} // namespace hepatica::cli
