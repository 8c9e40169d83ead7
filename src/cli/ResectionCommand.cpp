// hepatica-cli resection: functional segments I-VIII and the resection paths
// LHV, MHV, RHV, LPV, RPV from a liver and its portal and hepatic veins
// (labelmaps or closed surface meshes; docs/resection.md).
#include <chrono>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <vtkPolyData.h>

#include "CliParse.h"
#include "CliSupport.h"
#include "io/IOCommon.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "resection/HepatectomyPlan.h"
#include "resection/VirtualResection.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"

namespace hepatica::cli {

namespace {

struct ResectionArgs {
  std::string liver, portal, hepatic, outputDir, json, method = "territory", portalRoot, hepaticRoot, tumours, remove;
  double spacing = 1.0, pointSpacing = 2.0;
  bool quiet = false;
};

/// A mesh (kept as polydata) or a labelmap (every nonzero voxel).
struct Input {
  std::string path;
  vtkSmartPointer<vtkPolyData> mesh;
  PlacedMask mask;
};

Input readInput(const std::string& path) {
  Input in{path, nullptr, {}};
  const io::FileKind kind = io::detectFileKind(path);
  if (kind == io::FileKind::Model) {
    in.mesh = io::readModel(path)->polyData();
    if (!in.mesh || in.mesh->GetNumberOfPolys() == 0) throw io::IOError(path, "the mesh has no polygons");
    return in;
  }
  if (kind != io::FileKind::Volume && kind != io::FileKind::Segmentation) {
    io::detail::requireReadableFile(path);
    throw io::IOError(path, "neither a mesh (.vtk .vtp .stl .obj .ply) nor a labelmap (.seg.nrrd .nii.gz .nrrd .mha ...)");
  }
  try {
    in.mask = maskFromSegmentation(*io::readSegmentation(path), 0, path);
  } catch (const std::invalid_argument& e) {
    throw io::IOError(path, e.what());
  }
  if (countNonZero(in.mask.mask) == 0) throw io::IOError(path, "the labelmap is empty (no nonzero voxel)");
  return in;
}

/// The liver's grid: a labelmap's own, or `spacing` mm covering every mesh given.
PlacedMask liverGrid(const Input& liver, const std::vector<const Input*>& vessels, double spacing) {
  if (!liver.mesh) return liver.mask;
  std::array<double, 6> b;
  liver.mesh->GetBounds(b.data());
  for (const Input* v : vessels) {
    if (!v->mesh) continue;
    std::array<double, 6> vb;
    v->mesh->GetBounds(vb.data());
    for (int a = 0; a < 3; ++a) b[2 * a] = std::min(b[2 * a], vb[2 * a]), b[2 * a + 1] = std::max(b[2 * a + 1], vb[2 * a + 1]);
  }
  PlacedMask grid = gridCovering(b, spacing, 3.0 * spacing);
  voxeliseSurface(liver.mesh, grid);
  if (countNonZero(grid.mask) == 0) throw io::IOError(liver.path, "the mesh encloses no voxel (is it closed?)");
  return grid;
}

Mask onGrid(const Input& vessel, const PlacedMask& grid) {
  if (vessel.mesh) {
    PlacedMask m = grid;
    voxeliseSurface(vessel.mesh, m);
    if (countNonZero(m.mask) == 0) throw io::IOError(vessel.path, "the mesh encloses no voxel of the liver's grid");
    return m.mask;
  }
  return resampleNearest(vessel.mask, grid);
}

nlohmann::json reportOf(const HepatectomyPlan& plan, const ResectionArgs& a) {
  nlohmann::json segments = nlohmann::json::array();
  double sum = 0;
  for (int s = 1; s <= 8; ++s) {
    segments.push_back({{"name", segmentName(s)}, {"volume_ml", plan.segments.volumeML[s]}});
    sum += plan.segments.volumeML[s];
  }
  nlohmann::json paths = nlohmann::json::array(), pathInfo = nlohmann::json::array();
  for (const SurfaceCurve& c : plan.paths) {
    paths.push_back(c.name);
    pathInfo.push_back({{"name", c.name}, {"points", c.points.size()}, {"length_mm", c.length()}, {"closed", c.closed},
                        {"file", c.name + ".mrk.json"}});
  }
  const Vec3 b = plan.portal.bifurcationPoint(), c = plan.hepatic.confluence();
  return {{"liver_volume_ml", plan.segments.liverVolumeML},
          {"segments", segments},
          {"paths", paths},
          {"method", toString(plan.segments.method)},
          {"segments_file", "segments.seg.nrrd"},
          {"path_details", pathInfo},
          {"portal_bifurcation_lps", {b[0], b[1], b[2]}},
          {"hepatic_confluence_lps", {c[0], c[1], c[2]}},
          {"grid_spacing_mm", plan.segments.labels.geometry.spacing},
          {"unreached_voxels", plan.segments.unreachedVoxels},
          {"warnings", plan.warnings},
          {"seconds", {{"skeletons", plan.skeletonSeconds}, {"segments", plan.segmentSeconds}, {"paths", plan.pathSeconds}}}};
}

int runResection(const ResectionArgs& a) {
  if (!(a.spacing > 0)) throw BadInputError("--spacing must be > 0 mm");
  if (!(a.pointSpacing > 0)) throw BadInputError("--point-spacing must be > 0 mm");
  HepatectomyOptions options;
  if (a.method == "planar") options.segments.method = SegmentMethod::Planar;
  else if (a.method != "territory") throw BadInputError("--method must be 'territory' or 'planar', got '" + a.method + "'");
  if (!a.portalRoot.empty()) options.rules.portalRoot = parseTriple<double>(a.portalRoot, "--portal-root");
  if (!a.hepaticRoot.empty()) options.rules.hepaticRoot = parseTriple<double>(a.hepaticRoot, "--hepatic-root");
  options.pathPointSpacingMM = a.pointSpacing;
  if (!a.remove.empty()) parseSegmentList(a.remove); // refuse a bad list before the work
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("resection", a.quiet);
  progress.progress().report(0.0, "reading inputs");
  const Input liver = readInput(a.liver), portal = readInput(a.portal), hepatic = readInput(a.hepatic);
  HepatectomyInputs in;
  in.liver = liverGrid(liver, {&portal, &hepatic}, a.spacing);
  in.portal = onGrid(portal, in.liver);
  in.hepatic = onGrid(hepatic, in.liver);
  in.liverSurface = liver.mesh;
  Progress sub = progress.progress().sub(0.05, 0.95);
  const HepatectomyPlan plan = planHepatectomy(in, options, sub);
  nlohmann::json report = reportOf(plan, a);
  if (!a.remove.empty()) {
    Mask tumour;
    if (!a.tumours.empty()) tumour = onGrid(readInput(a.tumours), in.liver);
    const std::vector<int> removed = parseSegmentList(a.remove);
    const VirtualResection r = resectSegments(in.liver, plan.segments.labels, removed, a.tumours.empty() ? nullptr : &tumour);
    nlohmann::json names = nlohmann::json::array();
    for (int s : removed) names.push_back(segmentName(s));
    report["virtual_resection"] = {{"removed_segments", names},      {"resected_ml", r.volumes.resectedML},
                                   {"remnant_ml", r.volumes.remnantML}, {"tumour_ml", r.volumes.tumourML},
                                   {"flrv_ml", r.volumes.flrvML},       {"flrv_percent", r.volumes.flrvPercent}};
    if (a.json != "-")
      std::cout << "virtual resection of " << a.remove << ": resected " << r.volumes.resectedML << " ml, FLRV "
                << r.volumes.flrvML << " ml (" << r.volumes.flrvPercent << " % of the functional liver)\n";
  }
  std::filesystem::create_directories(a.outputDir);
  io::WriteOptions write;
  write.protectedInputs = {a.liver, a.portal, a.hepatic};
  if (!a.tumours.empty()) write.protectedInputs.push_back(a.tumours);
  for (const SurfaceCurve& c : plan.paths)
    io::writeMarkups(std::vector<vtkSmartPointer<MarkupsNode>>{curveToMarkups(c)},
                     (std::filesystem::path(a.outputDir) / (c.name + ".mrk.json")).string(), write);
  io::writeSegmentation(*segmentsToNode(plan.segments), (std::filesystem::path(a.outputDir) / "segments.seg.nrrd").string(),
                        write);
  report["seconds"]["total"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.json.empty()) writeJson(report, a.json);
  for (const std::string& w : plan.warnings) std::cerr << "resection: warning: " << w << "\n";
  if (a.json != "-") {
    std::cout << "liver " << plan.segments.liverVolumeML << " ml (" << toString(plan.segments.method) << " segments)\n";
    for (int s = 1; s <= 8; ++s) std::cout << "  " << segmentName(s) << ": " << plan.segments.volumeML[s] << " ml\n";
    std::cout << "paths:";
    for (const SurfaceCurve& c : plan.paths) std::cout << " " << c.name << " (" << int(c.length()) << " mm)";
    std::cout << "\nwrote " << a.outputDir << "\n";
  }
  return Success;
}

} // namespace

void addResectionCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("resection", "Functional (Couinaud) segments I-VIII and the resection paths LHV, MHV, "
                                              "RHV, LPV, RPV from the liver and its portal and hepatic veins");
  auto a = std::make_shared<ResectionArgs>();
  cmd->add_option("--liver", a->liver, "Liver: labelmap (.seg.nrrd .nii.gz .nrrd ...) or closed mesh (.vtk .stl ...)")
      ->required();
  cmd->add_option("--portal-veins", a->portal, "Portal venous tree: labelmap or closed mesh")->required();
  cmd->add_option("--hepatic-veins", a->hepatic, "Hepatic venous tree: labelmap or closed mesh")->required();
  cmd->add_option("--output-dir", a->outputDir, "Folder for LHV.mrk.json ... RPV.mrk.json and segments.seg.nrrd")
      ->required();
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_option("--method", a->method, "Segments: 'territory' (nearest portal branch inside vein-bounded sectors) "
                                         "or 'planar' (planes through the hepatic veins and the portal bifurcation)")
      ->capture_default_str();
  cmd->add_option("--spacing", a->spacing, "Voxel size (mm) of the grid meshes are voxelised onto (a labelmap liver "
                                           "keeps its own grid)")
      ->capture_default_str();
  cmd->add_option("--point-spacing", a->pointSpacing, "Distance (mm) between the control points of the paths")
      ->capture_default_str();
  cmd->add_option("--portal-root", a->portalRoot, "x,y,z (LPS mm) near the free end of the portal trunk (overrides the "
                                                  "automatic choice)");
  cmd->add_option("--hepatic-root", a->hepaticRoot, "x,y,z (LPS mm) near the hepatic veins' confluence with the IVC");
  cmd->add_option("--remove-segments", a->remove, "Virtual resection: segments to remove, e.g. II,III (reports the FLRV)");
  cmd->add_option("--tumours", a->tumours, "Tumours (labelmap or mesh), left out of the FLRV")->needs("--remove-segments");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("resection", [&] { return runResection(*a); }); });
}

} // namespace hepatica::cli
