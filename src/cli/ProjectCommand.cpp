// hepatica-cli project: a target liver's resection curves onto a source
// liver through landmark-aligned spherical maps (directly or through a
// reference liver), optionally compared with the
// source's own curves (Hausdorff statistics of the paper's Tables 4-5;
// docs/resection.md).
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "CliParse.h"
#include "CliSupport.h"
#include "io/MarkupsIO.h"
#include "mapping/MappingPipeline.h"
#include "plot/FigureFile.h"
#include "io/SegmentationIO.h"
#include "resection/LiverGrid.h"
#include "resection/projection/ProjectionStudy.h"
#include "resection/projection/SegmentProjection.h"
#include "scene/SegmentationNode.h"
#include "scene/MarkupsNode.h"

namespace hepatica::cli {

namespace {

struct ProjectArgs {
  std::string source, sourceLandmarks, target, targetLandmarks, targetCurves, output, sourceCurves, json, chart;
  std::string reference, referenceLandmarks;
  std::string targetSegments, sourceLabel, outputSegments;
  int sourceLabelValue = 0;
  double segmentGrid = 2.0;
  std::vector<std::string> subsets; // each a comma list or "all"
  double gamma = 10.0;
  bool refineShape = false;
  std::string curveModels; // --refine-curves MODEL.json
  CurveRefinementOptions curveRefinement;
  std::vector<std::string> notchAnchored; // --anchor-notch NAME,...
  bool anchorSuperior = false;            // --anchor-superior
  bool quiet = false;
};

nlohmann::json toJson(const CurveDistance& d) {
  return {{"max", d.max}, {"min", d.min}, {"mean", d.mean}, {"rms", d.rms}};
}

nlohmann::json curvesJson(const SubsetProjection& s) {
  nlohmann::json out = nlohmann::json::object();
  for (const NamedDistance& d : s.distances) out[d.curve] = toJson(d.distance);
  return out;
}

/// "all" (or nothing) means every label the two sets share.
LandmarkSubset parseSubset(const std::string& text) {
  LandmarkSubset s;
  s.name = text;
  if (text != "all") s.entries = splitCommaList(text);
  return s;
}

/// Each liver's conformal map once, for every subset (genus/topology refusals name the file).
MappedLiver mapped(const MappingMesh& m, Progress& progress) { return mapLiver(m.mesh, progress, m.path); }

ProjectionStudyInput studyInput(const ProjectArgs& a) {
  ProjectionStudyInput in;
  in.sourceLandmarks = readLandmarkFile(a.sourceLandmarks);
  in.targetLandmarks = readLandmarkFile(a.targetLandmarks);
  in.sourceLandmarksName = a.sourceLandmarks;
  in.targetLandmarksName = a.targetLandmarks;
  if (!a.reference.empty()) {
    in.referenceLandmarks = readLandmarkFile(a.referenceLandmarks);
    in.referenceLandmarksName = a.referenceLandmarks;
  }
  if (!a.targetCurves.empty()) {
    in.targetCurves = io::readMarkups(a.targetCurves);
    if (in.targetCurves.empty()) throw BadInputError(a.targetCurves + ": no curves");
  }
  if (!a.sourceCurves.empty()) in.sourceCurves = io::readMarkups(a.sourceCurves);
  for (const std::string& s : a.subsets.empty() ? std::vector<std::string>{"all"} : a.subsets)
    in.subsets.push_back(parseSubset(s));
  in.alignment.gamma = a.gamma;
  in.alignment.refineByShape = a.refineShape;
  if (!a.curveModels.empty()) {
    in.curveModels = readCurveModels(a.curveModels);
    in.curveRefinement = a.curveRefinement;
  }
  for (const std::string& names : a.notchAnchored)
    for (const std::string& n : splitCommaList(names)) in.notchAnchoredCurves.push_back(n);
  in.anchorSuperiorEnd = a.anchorSuperior;
  return in;
}

void printSummary(const ProjectArgs& a, const ProjectionStudy& study, const nlohmann::json& report) {
  const SubsetProjection& first = study.subsets.front();
  const std::string route = study.throughReference ? "through the reference " + a.reference : std::string("directly");
  if (!a.output.empty())
    std::cout << "projected " << first.projected.size() << " curves with " << first.labels.size() << " landmarks "
              << route << " to " << a.output << "\n";
  for (const SubsetProjection& s : study.subsets) {
    if (study.subsets.size() > 1) std::cout << "subset " << s.subset << ":\n";
    for (const NamedDistance& d : s.distances)
      std::cout << "  " << d.curve << ": max " << d.distance.max << " min " << d.distance.min << " mean "
                << d.distance.mean << " rms " << d.distance.rms << " mm\n";
  }
  if (report.contains("segments")) {
    std::cout << "projected " << report["segments"].size() << " segments " << route << " to " << a.outputSegments << "\n";
    for (const auto& seg : report["segments"])
      std::cout << "  " << seg["name"].get<std::string>() << ": " << seg["volume_ml"].get<double>() << " ml (target "
                << seg["target_volume_ml"].get<double>() << " ml)\n";
  }
}

void checkOptions(const ProjectArgs& a) {
  if (!a.chart.empty() && a.sourceCurves.empty())
    throw BadInputError("--chart " + a.chart + ": needs --source-curves (the chart shows distances to them)");
  if (a.reference.empty() != a.referenceLandmarks.empty())
    throw BadInputError(a.reference.empty() ? "--reference-landmarks " + a.referenceLandmarks + ": needs --reference"
                                            : "--reference " + a.reference + ": needs --reference-landmarks");
  if (a.targetCurves.empty() && a.targetSegments.empty())
    throw BadInputError("nothing to project: give --target-curves and/or --target-segments");
  if (a.targetCurves.empty() != a.output.empty())
    throw BadInputError(a.output.empty() ? "--target-curves " + a.targetCurves + ": needs --output"
                                         : "--output " + a.output + ": needs --target-curves");
  if (!a.sourceCurves.empty() && a.targetCurves.empty())
    throw BadInputError("--source-curves " + a.sourceCurves + ": needs --target-curves");
  if (!a.notchAnchored.empty() && a.targetCurves.empty())
    throw BadInputError("--anchor-notch: needs --target-curves (it names the curves to anchor)");
  if (a.anchorSuperior && a.notchAnchored.empty())
    throw BadInputError("--anchor-superior: needs --anchor-notch (the curves whose ends are anchored)");
  if (!a.targetSegments.empty() && (a.sourceLabel.empty() || a.outputSegments.empty()))
    throw BadInputError("--target-segments " + a.targetSegments + ": needs --source-label and --output-segments");
  if (a.targetSegments.empty() && !(a.sourceLabel.empty() && a.outputSegments.empty()))
    throw BadInputError("--source-label / --output-segments: need --target-segments");
}

/// The target's segments onto the source's label grid along the first subset's route.
nlohmann::json projectSegmentFiles(const ProjectArgs& a, const ProjectionRoute& route, const io::WriteOptions& write,
                                   Progress& progress) {
  const auto targetSegments = io::readSegmentation(a.targetSegments);
  PlacedMask liver;
  try {
    liver = maskFromSegmentation(*io::readSegmentation(a.sourceLabel), a.sourceLabelValue, a.sourceLabel);
  } catch (const std::invalid_argument& e) {
    throw BadInputError(e.what());
  }
  SegmentProjectionOptions options;
  options.gridSpacing = a.segmentGrid;
  SegmentProjectionResult r;
  try {
    r = projectSegments(route, *targetSegments, liver, options, progress);
  } catch (const std::invalid_argument& e) {
    throw BadInputError(a.targetSegments + " -> " + a.sourceLabel + ": " + e.what());
  }
  io::writeSegmentation(*r.segments, a.outputSegments, write);
  nlohmann::json list = nlohmann::json::array();
  for (const ProjectedSegmentVolume& v : r.volumes)
    list.push_back({{"name", v.name}, {"volume_ml", v.sourceML}, {"target_volume_ml", v.targetML}});
  return {{"segments", list},
          {"source_liver_ml", r.sourceLiverML},
          {"segment_transfer",
           {{"method", "harmonic"}, {"grid_spacing_mm", options.gridSpacing}, {"unknowns", r.harmonicUnknowns},
            {"iterations", r.solverIterations}, {"flooded_voxels", r.outsideTargetVoxels}, {"seconds", r.seconds}}}};
}

int runProject(const ProjectArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("project", a.quiet);
  checkOptions(a);
  const MappingMesh sourceMesh = readMappingMesh(a.source), targetMesh = readMappingMesh(a.target);
  ProjectionStudyInput in = studyInput(a);
  const bool viaReference = !a.reference.empty();
  // Conformal maps take most of the time: 15 % per liver, the alignments the rest.
  auto share = [&](int k) { return progress.progress().sub(0.15 * k, 0.15 * (k + 1)); };
  Progress ps = share(0), pt = share(1), pr = share(2);
  const MappedLiver source = mapped(sourceMesh, ps), target = mapped(targetMesh, pt);
  MappedLiver reference;
  if (viaReference) {
    reference = mapped(readMappingMesh(a.reference), pr);
    in.reference = &reference;
  }
  const double mapShare = viaReference ? 0.45 : 0.3, alignEnd = a.targetSegments.empty() ? 0.95 : 0.75;
  in.source = &source;
  in.target = &target;
  Progress align = progress.progress().sub(mapShare, alignEnd);
  const ProjectionStudy study = runProjectionStudy(in, align);
  const SubsetProjection& first = study.subsets.front();
  if (!in.sourceCurves.empty())
    for (const SubsetProjection& s : study.subsets)
      if (s.distances.empty())
        throw BadInputError(a.sourceCurves + ": no curve named like one of " + a.targetCurves + " (curves are matched by name)");
  io::WriteOptions write;
  write.protectedInputs = {a.source, a.target, a.sourceLandmarks, a.targetLandmarks};
  for (const std::string* f : {&a.targetCurves, &a.sourceCurves, &a.reference, &a.referenceLandmarks, &a.targetSegments, &a.sourceLabel})
    if (!f->empty()) write.protectedInputs.push_back(*f);
  nlohmann::json report = {{"curves", curvesJson(first)},
                           {"route", viaReference ? "reference" : "direct"},
                           {"landmarks", first.labels},
                           {"landmark_mismatch_after", first.route.landmarkMismatchAfter()},
                           {"projected", first.projected.size()},
                           {"warnings", study.warnings}};
  if (!a.targetSegments.empty()) {
    Progress segments = progress.progress().sub(alignEnd, 0.98);
    report.update(projectSegmentFiles(a, first.route, write, segments));
  }
  if (!a.output.empty()) io::writeMarkups(first.projected, a.output, write);
  if (viaReference) report["reference"] = a.reference;
  if (a.refineShape) {
    double moved = 0; // mean over the legs of the sphere displacement, degrees
    for (const LiverCorrespondence& leg : first.route.legs) moved += leg.refinementMeanDisplacement * 180.0 / M_PI;
    report["shape_refinement"] = {{"mean_sphere_displacement_deg", moved / double(first.route.legs.size())}};
  }
  if (!a.curveModels.empty())
    report["curve_refinement"] = {{"model", a.curveModels}, {"refined", first.refined},
                                  {"corridor_mm", a.curveRefinement.corridorRadius},
                                  {"end_radius_mm", a.curveRefinement.endRadius},
                                  {"shift_radius_mm", a.curveRefinement.shiftRadius}};
  if (!a.notchAnchored.empty())
    report["notch_anchor"] = {{"anchored", first.anchored}, {"superior_end", a.anchorSuperior}};
  if (!first.distances.empty()) report["average"] = toJson(first.average);
  if (study.subsets.size() > 1 && !in.sourceCurves.empty()) {
    nlohmann::json all = nlohmann::json::object();
    for (const SubsetProjection& s : study.subsets)
      all[s.subset] = {{"curves", curvesJson(s)}, {"average", toJson(s.average)}, {"landmarks", s.labels}};
    report["subsets"] = all;
  }
  if (!a.chart.empty()) plot::writeFigure(subsetChart(study), a.chart);
  const bool summary = finishReport(report, a.json, start);
  for (const auto& w : study.warnings) std::cerr << "project: warning: " << w << "\n";
  if (summary) printSummary(a, study, report);
  return Success;
}

} // namespace

void addProjectCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("project", "Project a target liver's resection curves onto a source liver through "
                                            "landmark-aligned spherical maps; Hausdorff statistics against the source's own");
  auto a = std::make_shared<ProjectArgs>();
  cmd->add_option("--source", a->source, "Source liver surface (closed, genus 0)")->required();
  cmd->add_option("--source-landmarks", a->sourceLandmarks, "Source landmarks (.mrk.json or .csv)")->required();
  cmd->add_option("--target", a->target, "Target liver surface")->required();
  cmd->add_option("--target-landmarks", a->targetLandmarks, "Target landmarks, matched to the source's by label")->required();
  cmd->add_option("--target-curves", a->targetCurves, "Curves on the target (.mrk.json)");
  cmd->add_option("--output", a->output, "Projected curves (.mrk.json), each keeping its name (with --target-curves)");
  cmd->add_option("--target-segments", a->targetSegments,
                  "Segments over the target liver (.seg.nrrd or labelmap) to project onto the source liver");
  cmd->add_option("--source-label", a->sourceLabel, "The source liver's voxels (labelmap or .seg.nrrd; nonzero = liver)");
  cmd->add_option("--source-label-value", a->sourceLabelValue, "Only this label of --source-label is the liver (0 = any)")
      ->capture_default_str();
  cmd->add_option("--output-segments", a->outputSegments, "Projected segments (.seg.nrrd), on the source label's grid");
  cmd->add_option("--segment-grid", a->segmentGrid, "Grid (mm) of the harmonic extension into the volume")
      ->capture_default_str();
  cmd->add_option("--source-curves", a->sourceCurves, "The source's own curves, matched by name, for the distances");
  cmd->add_option("--landmark-subset", a->subsets,
                  "Comma-separated labels (or 1-based positions), e.g. 1,2,3,4,10, or 'all'; repeat to compare subsets "
                  "(outputs and top-level report keys are the first subset's)");
  cmd->add_option("--chart", a->chart, "With --source-curves: bar chart of mean and RMS distance per curve and subset "
                                        "(.png or .svg)");
  cmd->add_option("--reference", a->reference,
                  "Reference liver surface: project target -> reference -> source instead of directly");
  cmd->add_option("--reference-landmarks", a->referenceLandmarks,
                  "Reference landmarks, with every label the source and target share (needs --reference)");
  cmd->add_option("--gamma", a->gamma, "FLASH landmark weight")->capture_default_str();
  cmd->add_flag("--refine-shape", a->refineShape,
                "After the landmark alignment, warp the source's sphere so that the two livers' hull depth and "
                "concavity match (coarse to fine, fold-free; docs/mapping.md)");
  cmd->add_option("--refine-curves", a->curveModels,
                  "Curve-likelihood models (.json from hepatica-cli curve-model): each projected curve named like a "
                  "model's curve is refined on the source to the likeliest path near it (docs/resection.md)");
  cmd->add_option("--refine-corridor", a->curveRefinement.corridorRadius,
                  "With --refine-curves: mm around the projected curve the refined one may use")
      ->capture_default_str();
  cmd->add_option("--refine-end-radius", a->curveRefinement.endRadius,
                  "With --refine-curves: mm each end may move to the likeliest vertex, never towards the other end "
                  "(0: kept)")
      ->capture_default_str();
  cmd->add_option("--refine-shift", a->curveRefinement.shiftRadius,
                  "With --refine-curves: mm within which the projected curve is first moved as a whole to where it "
                  "is likeliest (0: not moved)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--anchor-notch", a->notchAnchored,
                  "Curves (names, comma-separated) whose end at the umbilical notch is put on the source's proposed "
                  "notch (shape-model-11 landmark 3 on both livers), the shift faded along the curve; a refinement "
                  "keeps that end (a falciform ligament; docs/resection.md \"Session 10\")");
  cmd->add_flag("--anchor-superior", a->anchorSuperior,
                "With --anchor-notch: the curve's other end on the source's proposed superior end of the ligament "
                "(hepatectomy-11 landmark 1) too");
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("project", [&] { return runProject(*a); }); });
}

} // namespace hepatica::cli
