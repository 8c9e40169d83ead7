// hepatica-cli project: a target liver's resection curves onto a source
// liver through landmark-aligned spherical maps, optionally compared with the
// source's own curves (Hausdorff statistics of the paper's Tables 4-5;
// docs/resection.md).
#include <chrono>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "CliParse.h"
#include "CliSupport.h"
#include "io/MarkupsIO.h"
#include "mapping/MappingPipeline.h"
#include "resection/projection/CurveProjection.h"
#include "scene/MarkupsNode.h"

namespace hepatica::cli {

namespace {

struct ProjectArgs {
  std::string source, sourceLandmarks, target, targetLandmarks, targetCurves, output, sourceCurves, subset, json;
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

int runProject(const ProjectArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("project", a.quiet);
  MappingMesh source = readMappingMesh(a.source), target = readMappingMesh(a.target);
  const LandmarkPairs pairs = matchLandmarks(readLandmarkFile(a.sourceLandmarks), readLandmarkFile(a.targetLandmarks),
                                             splitCommaList(a.subset));
  std::vector<std::string> warnings;
  const std::vector<int> lmSource = landmarkVertices(source.mesh, pairs.source, pairs.labels, warnings);
  const std::vector<int> lmTarget = landmarkVertices(target.mesh, pairs.target, pairs.labels, warnings);
  const auto curves = io::readMarkups(a.targetCurves);
  if (curves.empty()) throw BadInputError(a.targetCurves + ": no curves");
  std::vector<vtkSmartPointer<MarkupsNode>> sourceCurves;
  if (!a.sourceCurves.empty()) sourceCurves = io::readMarkups(a.sourceCurves);
  Progress mapping = progress.progress().sub(0.0, 0.9);
  const LiverCorrespondence c = correspondLivers(source.mesh, lmSource, target.mesh, lmTarget, a.gamma, mapping);
  const double tolerance = 2.0 * meanEdgeLength(target.mesh.V, target.mesh.F);
  std::vector<vtkSmartPointer<MarkupsNode>> projected;
  nlohmann::json perCurve = nlohmann::json::object();
  std::vector<CurveDistance> distances;
  for (const auto& curve : curves) {
    const std::vector<Vec3> pts = pointsOf(*curve);
    if (pts.empty()) {
      warnings.push_back(curve->name() + ": no defined points, skipped");
      continue;
    }
    const double off = farthestFromVertices(pts, target.mesh);
    if (off > tolerance)
      warnings.push_back(curve->name() + ": a point lies " + std::to_string(off) +
                         " mm from the target surface; snapped to the closest surface point");
    auto out = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
    out->setName(curve->name());
    out->setType(curve->type());
    const std::vector<Vec3> moved = projectTargetCurve(c, pts);
    for (const Vec3& p : moved) out->addPoint(p);
    projected.push_back(out);
    for (const auto& own : sourceCurves)
      if (own->name() == curve->name()) {
        distances.push_back(curveDistance(moved, pointsOf(*own)));
        perCurve[curve->name()] = toJson(distances.back());
      }
  }
  if (projected.empty()) throw BadInputError(a.targetCurves + ": no curve with defined points");
  if (!sourceCurves.empty() && distances.empty())
    throw BadInputError(a.sourceCurves + ": no curve named like one of " + a.targetCurves + " (curves are matched by name)");
  io::WriteOptions write;
  write.protectedInputs = {a.source, a.target, a.sourceLandmarks, a.targetLandmarks, a.targetCurves};
  if (!a.sourceCurves.empty()) write.protectedInputs.push_back(a.sourceCurves);
  io::writeMarkups(projected, a.output, write);
  nlohmann::json report = {{"curves", perCurve},
                           {"landmarks", pairs.labels},
                           {"landmark_mismatch_after", c.landmarkMismatchAfter},
                           {"projected", projected.size()},
                           {"warnings", warnings}};
  if (!distances.empty()) report["average"] = toJson(averageDistance(distances));
  report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.json.empty()) writeJson(report, a.json);
  for (const auto& w : warnings) std::cerr << "project: warning: " << w << "\n";
  if (a.json != "-") {
    std::cout << "projected " << projected.size() << " curves with " << pairs.labels.size() << " landmarks to "
              << a.output << "\n";
    for (auto it = perCurve.begin(); it != perCurve.end(); ++it)
      std::cout << "  " << it.key() << ": max " << it.value()["max"] << " min " << it.value()["min"] << " mean "
                << it.value()["mean"] << " rms " << it.value()["rms"] << " mm\n";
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
  cmd->add_option("--landmark-subset", a->subset, "Comma-separated labels (or 1-based positions), e.g. 1,2,3,4,10");
  cmd->add_option("--gamma", a->gamma, "FLASH landmark weight")->capture_default_str();
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("project", [&] { return runProject(*a); }); });
}

} // namespace hepatica::cli
