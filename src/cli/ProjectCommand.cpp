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
#include "resection/projection/ProjectionStudy.h"
#include "scene/MarkupsNode.h"

namespace hepatica::cli {

namespace {

struct ProjectArgs {
  std::string source, sourceLandmarks, target, targetLandmarks, targetCurves, output, sourceCurves, json, chart;
  std::string reference, referenceLandmarks;
  std::vector<std::string> subsets; // each a comma list or "all"
  double gamma = 10.0;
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
  in.targetCurves = io::readMarkups(a.targetCurves);
  if (in.targetCurves.empty()) throw BadInputError(a.targetCurves + ": no curves");
  if (!a.sourceCurves.empty()) in.sourceCurves = io::readMarkups(a.sourceCurves);
  for (const std::string& s : a.subsets.empty() ? std::vector<std::string>{"all"} : a.subsets)
    in.subsets.push_back(parseSubset(s));
  in.gamma = a.gamma;
  return in;
}

int runProject(const ProjectArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("project", a.quiet);
  if (!a.chart.empty() && a.sourceCurves.empty())
    throw BadInputError("--chart " + a.chart + ": needs --source-curves (the chart shows distances to them)");
  if (a.reference.empty() != a.referenceLandmarks.empty())
    throw BadInputError(a.reference.empty() ? "--reference-landmarks " + a.referenceLandmarks + ": needs --reference"
                                            : "--reference " + a.reference + ": needs --reference-landmarks");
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
  const double mapShare = viaReference ? 0.45 : 0.3;
  in.source = &source;
  in.target = &target;
  Progress align = progress.progress().sub(mapShare, 0.95);
  const ProjectionStudy study = runProjectionStudy(in, align);
  const SubsetProjection& first = study.subsets.front();
  if (!in.sourceCurves.empty())
    for (const SubsetProjection& s : study.subsets)
      if (s.distances.empty())
        throw BadInputError(a.sourceCurves + ": no curve named like one of " + a.targetCurves + " (curves are matched by name)");
  io::WriteOptions write;
  write.protectedInputs = {a.source, a.target, a.sourceLandmarks, a.targetLandmarks, a.targetCurves};
  if (!a.sourceCurves.empty()) write.protectedInputs.push_back(a.sourceCurves);
  if (viaReference) write.protectedInputs.insert(write.protectedInputs.end(), {a.reference, a.referenceLandmarks});
  io::writeMarkups(first.projected, a.output, write);
  nlohmann::json report = {{"curves", curvesJson(first)},
                           {"route", viaReference ? "reference" : "direct"},
                           {"landmarks", first.labels},
                           {"landmark_mismatch_after", first.route.landmarkMismatchAfter()},
                           {"projected", first.projected.size()},
                           {"warnings", study.warnings}};
  if (viaReference) report["reference"] = a.reference;
  if (!first.distances.empty()) report["average"] = toJson(first.average);
  if (study.subsets.size() > 1 && !in.sourceCurves.empty()) {
    nlohmann::json all = nlohmann::json::object();
    for (const SubsetProjection& s : study.subsets)
      all[s.subset] = {{"curves", curvesJson(s)}, {"average", toJson(s.average)}, {"landmarks", s.labels}};
    report["subsets"] = all;
  }
  if (!a.chart.empty()) plot::writeFigure(subsetChart(study), a.chart);
  report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.json.empty()) writeJson(report, a.json);
  for (const auto& w : study.warnings) std::cerr << "project: warning: " << w << "\n";
  if (a.json != "-") {
    std::cout << "projected " << first.projected.size() << " curves with " << first.labels.size() << " landmarks "
              << (viaReference ? "through the reference " + a.reference : std::string("directly")) << " to " << a.output
              << "\n";
    for (const SubsetProjection& s : study.subsets) {
      if (study.subsets.size() > 1) std::cout << "subset " << s.subset << ":\n";
      for (const NamedDistance& d : s.distances)
        std::cout << "  " << d.curve << ": max " << d.distance.max << " min " << d.distance.min << " mean "
                  << d.distance.mean << " rms " << d.distance.rms << " mm\n";
    }
  }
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
  cmd->add_option("--target-curves", a->targetCurves, "Curves on the target (.mrk.json)")->required();
  cmd->add_option("--output", a->output, "Projected curves (.mrk.json), each keeping its name")->required();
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
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("project", [&] { return runProject(*a); }); });
}

} // namespace hepatica::cli
