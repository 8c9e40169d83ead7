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
#include "resection/PlanInputs.h"
#include "resection/ResectionReport.h"
#include "resection/VirtualResection.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"

namespace hepatica::cli {

namespace {

struct ResectionArgs {
  std::string liver, portal, hepatic, outputDir, json, method = "territory", leftBoundary = "umbilical", portalRoot, hepaticRoot, tumours, remove;
  double spacing = 1.0, pointSpacing = 2.0;
  bool quiet = false;
};

int runResection(const ResectionArgs& a) {
  if (!(a.spacing > 0)) throw BadInputError("--spacing must be > 0 mm");
  if (!(a.pointSpacing > 0)) throw BadInputError("--point-spacing must be > 0 mm");
  HepatectomyOptions options;
  if (a.method == "planar") options.segments.method = SegmentMethod::Planar;
  else if (a.method != "territory") throw BadInputError("--method must be 'territory' or 'planar', got '" + a.method + "'");
  if (a.leftBoundary == "lhv") options.segments.umbilicalFissure = false;
  else if (a.leftBoundary != "umbilical")
    throw BadInputError("--left-boundary must be 'umbilical' or 'lhv', got '" + a.leftBoundary + "'");
  if (!a.portalRoot.empty()) options.rules.portalRoot = parseTriple<double>(a.portalRoot, "--portal-root");
  if (!a.hepaticRoot.empty()) options.rules.hepaticRoot = parseTriple<double>(a.hepaticRoot, "--hepatic-root");
  options.pathPointSpacingMM = a.pointSpacing;
  if (!a.remove.empty()) parseSegmentList(a.remove); // refuse a bad list before the work
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("resection", a.quiet);
  progress.progress().report(0.0, "reading inputs");
  const PlanSource liver = readPlanSource(a.liver), portal = readPlanSource(a.portal), hepatic = readPlanSource(a.hepatic);
  const HepatectomyInputs in = planInputs(liver, portal, hepatic, a.spacing);
  Progress sub = progress.progress().sub(0.05, 0.95);
  const HepatectomyPlan plan = planHepatectomy(in, options, sub);
  nlohmann::json report = planReport(plan);
  if (!a.remove.empty()) {
    Mask tumour;
    if (!a.tumours.empty()) tumour = onPlanGrid(readPlanSource(a.tumours), in.liver);
    const std::vector<int> removed = parseSegmentList(a.remove);
    const VirtualResection r = resectSegments(in.liver, plan.segments.labels, removed, a.tumours.empty() ? nullptr : &tumour);
    ResectionChoice choice;
    choice.removedSegments = removed;
    report["virtual_resection"] = virtualResectionReport(r, choice, &plan.segments.labels);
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
  const bool summary = finishReport(report, a.json, start, "/seconds/total");
  for (const std::string& w : plan.warnings) std::cerr << "resection: warning: " << w << "\n";
  if (summary) {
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
  cmd->add_option("--left-boundary", a->leftBoundary, "Segment IV | II, III: 'umbilical' (the umbilical fissure, along "
                                                      "the left portal vein's umbilical portion) or 'lhv' (the left "
                                                      "hepatic vein, Bismuth)")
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
