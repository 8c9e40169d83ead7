// hepatica-cli project: a target liver's resection curves onto a source
// liver through landmark-aligned spherical maps, optionally compared with the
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
#include "resection/projection/CurveProjection.h"
#include "scene/MarkupsNode.h"

namespace hepatica::cli {

namespace {

struct ProjectArgs {
  std::string source, sourceLandmarks, target, targetLandmarks, targetCurves, output, sourceCurves, json, chart;
  std::vector<std::string> subsets; // each a comma list or "all"
  double gamma = 10.0;
  bool quiet = false;
};

std::vector<Vec3> pointsOf(const MarkupsNode& n) {
  std::vector<Vec3> out;
  for (const ControlPoint& p : n.points())
    if (p.status == PositionStatus::Defined) out.push_back(p.position);
  return out;
}

nlohmann::json toJson(const CurveDistance& d) {
  return {{"max", d.max}, {"min", d.min}, {"mean", d.mean}, {"rms", d.rms}};
}

/// The farthest curve point from the surface's vertices (a cheap bound on how far off the surface it is).
double farthestFromVertices(const std::vector<Vec3>& pts, const TriMesh& m) {
  double worst = 0;
  for (const Vec3& p : pts) {
    const Eigen::RowVector3d q(p[0], p[1], p[2]);
    worst = std::max(worst, std::sqrt((m.V.rowwise() - q).rowwise().squaredNorm().minCoeff()));
  }
  return worst;
}

/// "all" (or nothing) means every label the two sets share.
std::vector<std::string> subsetEntries(const std::string& subset) {
  return subset == "all" ? std::vector<std::string>{} : splitCommaList(subset);
}

struct SubsetResult {
  LandmarkPairs pairs;
  double mismatchAfter = 0;
  std::vector<vtkSmartPointer<MarkupsNode>> projected;
  nlohmann::json perCurve = nlohmann::json::object();
  std::vector<CurveDistance> distances;
};

SubsetResult projectWithSubset(const ProjectArgs& a, const std::string& subset, const MappingMesh& source,
                               const MappingMesh& target, const std::vector<vtkSmartPointer<MarkupsNode>>& curves,
                               const std::vector<vtkSmartPointer<MarkupsNode>>& sourceCurves,
                               std::vector<std::string>& warnings, Progress& progress) {
  SubsetResult r;
  r.pairs = matchLandmarks(readLandmarkFile(a.sourceLandmarks), readLandmarkFile(a.targetLandmarks), subsetEntries(subset));
  std::vector<std::string> snapWarnings;
  const std::vector<int> lmSource = landmarkVertices(source.mesh, r.pairs.source, r.pairs.labels, snapWarnings);
  const std::vector<int> lmTarget = landmarkVertices(target.mesh, r.pairs.target, r.pairs.labels, snapWarnings);
  // Subsets share landmarks: a far-off landmark is reported once, not once per subset.
  for (const std::string& w : snapWarnings)
    if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
  const LiverCorrespondence c = correspondLivers(source.mesh, lmSource, target.mesh, lmTarget, a.gamma, progress);
  r.mismatchAfter = c.landmarkMismatchAfter;
  for (const auto& curve : curves) {
    const std::vector<Vec3> pts = pointsOf(*curve);
    if (pts.empty()) continue;
    auto out = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
    out->setName(curve->name());
    out->setType(curve->type());
    const std::vector<Vec3> moved = projectTargetCurve(c, pts);
    for (const Vec3& p : moved) out->addPoint(p);
    r.projected.push_back(out);
    for (const auto& own : sourceCurves)
      if (own->name() == curve->name()) {
        r.distances.push_back(curveDistance(moved, pointsOf(*own)));
        r.perCurve[curve->name()] = toJson(r.distances.back());
      }
  }
  return r;
}

/// Curve-problem warnings once, not once per subset.
void checkCurves(const std::vector<vtkSmartPointer<MarkupsNode>>& curves, const TriMesh& target,
                 std::vector<std::string>& warnings) {
  const double tolerance = 2.0 * meanEdgeLength(target.V, target.F);
  for (const auto& curve : curves) {
    const std::vector<Vec3> pts = pointsOf(*curve);
    if (pts.empty()) {
      warnings.push_back(curve->name() + ": no defined points, skipped");
      continue;
    }
    const double off = farthestFromVertices(pts, target);
    if (off > tolerance)
      warnings.push_back(curve->name() + ": a point lies " + std::to_string(off) +
                         " mm from the target surface; snapped to the closest surface point");
  }
}

/// The paper's Figure 10: per curve, one bar per subset (mean Hausdorff
/// distance), the RMS drawn as a second series so both statistics of the
/// tables are visible without reading whiskers as a spread.
plot::Figure subsetChart(const std::vector<std::string>& names, const std::vector<SubsetResult>& results) {
  plot::Panel panel;
  panel.title = "Projected vs own curves";
  panel.xLabel = "curve";
  panel.yLabel = "distance (mm)";
  for (auto it = results.front().perCurve.begin(); it != results.front().perCurve.end(); ++it)
    panel.categories.push_back(it.key());
  for (size_t s = 0; s < results.size(); ++s)
    for (const char* stat : {"mean", "rms"}) {
      plot::BarSeries bars;
      bars.name = names[s] + " " + stat;
      bars.color = plot::paletteColor(int(2 * s + (std::string(stat) == "rms")));
      for (const std::string& curve : panel.categories)
        bars.values.push_back(results[s].perCurve.contains(curve) ? results[s].perCurve[curve][stat].get<double>() : 0.0);
      panel.bars.push_back(bars);
    }
  panel.yMin = 0.0;
  plot::Figure figure;
  figure.title = "Landmark subsets";
  figure.columns = 1;
  figure.panelWidth = std::max(480, 120 * int(panel.categories.size() * results.size()));
  figure.panels.push_back(panel);
  return figure;
}

int runProject(const ProjectArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("project", a.quiet);
  if (!a.chart.empty() && a.sourceCurves.empty())
    throw BadInputError("--chart " + a.chart + ": needs --source-curves (the chart shows distances to them)");
  MappingMesh source = readMappingMesh(a.source), target = readMappingMesh(a.target);
  const std::vector<std::string> subsets = a.subsets.empty() ? std::vector<std::string>{"all"} : a.subsets;
  std::vector<std::string> warnings;
  const auto curves = io::readMarkups(a.targetCurves);
  if (curves.empty()) throw BadInputError(a.targetCurves + ": no curves");
  std::vector<vtkSmartPointer<MarkupsNode>> sourceCurves;
  if (!a.sourceCurves.empty()) sourceCurves = io::readMarkups(a.sourceCurves);
  checkCurves(curves, target.mesh, warnings);
  std::vector<SubsetResult> results;
  for (size_t s = 0; s < subsets.size(); ++s) {
    const double step = 0.9 / double(subsets.size());
    Progress mapping = progress.progress().sub(step * double(s), step * double(s + 1));
    results.push_back(projectWithSubset(a, subsets[s], source, target, curves, sourceCurves, warnings, mapping));
    if (results.back().projected.empty()) throw BadInputError(a.targetCurves + ": no curve with defined points");
    if (!sourceCurves.empty() && results.back().distances.empty())
      throw BadInputError(a.sourceCurves + ": no curve named like one of " + a.targetCurves + " (curves are matched by name)");
  }
  const SubsetResult& first = results.front();
  io::WriteOptions write;
  write.protectedInputs = {a.source, a.target, a.sourceLandmarks, a.targetLandmarks, a.targetCurves};
  if (!a.sourceCurves.empty()) write.protectedInputs.push_back(a.sourceCurves);
  io::writeMarkups(first.projected, a.output, write);
  nlohmann::json report = {{"curves", first.perCurve},
                           {"landmarks", first.pairs.labels},
                           {"landmark_mismatch_after", first.mismatchAfter},
                           {"projected", first.projected.size()},
                           {"warnings", warnings}};
  if (!first.distances.empty()) report["average"] = toJson(averageDistance(first.distances));
  if (results.size() > 1 && !sourceCurves.empty()) {
    nlohmann::json all = nlohmann::json::object();
    for (size_t s = 0; s < results.size(); ++s)
      all[subsets[s]] = {{"curves", results[s].perCurve},
                         {"average", toJson(averageDistance(results[s].distances))},
                         {"landmarks", results[s].pairs.labels}};
    report["subsets"] = all;
  }
  if (!a.chart.empty()) plot::writeFigure(subsetChart(subsets, results), a.chart);
  report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.json.empty()) writeJson(report, a.json);
  for (const auto& w : warnings) std::cerr << "project: warning: " << w << "\n";
  if (a.json != "-") {
    std::cout << "projected " << first.projected.size() << " curves with " << first.pairs.labels.size()
              << " landmarks to " << a.output << "\n";
    for (size_t s = 0; s < results.size(); ++s) {
      if (results.size() > 1) std::cout << "subset " << subsets[s] << ":\n";
      for (auto it = results[s].perCurve.begin(); it != results[s].perCurve.end(); ++it)
        std::cout << "  " << it.key() << ": max " << it.value()["max"] << " min " << it.value()["min"] << " mean "
                  << it.value()["mean"] << " rms " << it.value()["rms"] << " mm\n";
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
  cmd->add_option("--gamma", a->gamma, "FLASH landmark weight")->capture_default_str();
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("project", [&] { return runProject(*a); }); });
}

} // namespace hepatica::cli
