// hepatica-cli curve-model: a curve likelihood (e.g. of the falciform
// ligament) learned from livers on which the curve is marked, for
// `project --refine-curves` (resection/projection/CurveLikelihood.h,
// docs/resection.md "Curve-feature refinement").
#include <chrono>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "CliParse.h"
#include "CliSupport.h"
#include "io/MarkupsIO.h"
#include "io/TextFile.h"
#include "mapping/MappingPipeline.h"
#include "resection/projection/CurveLikelihood.h"
#include "scene/MarkupsNode.h"

namespace hepatica::cli {

namespace {

struct CurveModelArgs {
  std::vector<std::string> annotated; // each "MESH,CURVES"
  std::vector<std::string> curves;    // names to learn
  std::string output, json;
  CurveTrainingOptions training;
  bool quiet = false;
};

std::vector<Vec3> namedCurve(const std::string& file, const std::string& name) {
  for (const auto& node : io::readMarkups(file)) {
    if (node->name() != name) continue;
    std::vector<Vec3> out;
    for (const ControlPoint& p : node->points())
      if (p.status == PositionStatus::Defined) out.push_back(p.position);
    if (out.empty()) throw BadInputError(file + ": curve '" + name + "' has no defined points");
    return out;
  }
  throw BadInputError(file + ": no curve named '" + name + "' (every annotated liver needs each --curve)");
}

int runCurveModel(const CurveModelArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("curve-model", a.quiet);
  if (a.annotated.empty()) throw BadInputError("--annotated: give at least one annotated liver");
  std::vector<MappingMesh> meshes;
  std::vector<std::string> curveFiles;
  for (const std::string& t : a.annotated) {
    const std::vector<std::string> parts = splitCommaList(t);
    if (parts.size() != 2) throw BadInputError("--annotated " + t + ": needs MESH,CURVES (two files, comma-separated)");
    meshes.push_back(readMappingMesh(parts[0]));
    curveFiles.push_back(parts[1]);
  }
  std::vector<std::shared_ptr<const ShapeFeatures>> features;
  for (size_t i = 0; i < meshes.size(); ++i) {
    features.push_back(std::make_shared<const ShapeFeatures>(curveFeatures(meshes[i].mesh)));
    progress.progress().report(0.8 * double(i + 1) / double(meshes.size()), "features");
  }
  std::vector<CurveLikelihoodModel> models;
  nlohmann::json report = {{"annotated_livers", meshes.size()}, {"models", nlohmann::json::array()}};
  for (const std::string& name : a.curves) {
    std::vector<AnnotatedCurve> livers;
    for (size_t i = 0; i < meshes.size(); ++i)
      livers.push_back({meshes[i].path, &meshes[i].mesh, features[i], namedCurve(curveFiles[i], name)});
    models.push_back(trainCurveLikelihood(name, livers, {}, a.training));
    // On the training livers themselves: an upper bound, not a validation (docs/resection.md has the leave-out).
    nlohmann::json auc = nlohmann::json::object();
    for (size_t i = 0; i < livers.size(); ++i)
      auc[meshes[i].path] = rocAuc(models.back().probability(*features[i]),
                                   curveLabels(meshes[i].mesh, livers[i].curve, a.training));
    report["models"].push_back({{"curve", name}, {"training_auc_vs_corridor", auc}});
  }
  io::WriteOptions write;
  for (const std::string& t : a.annotated)
    for (const std::string& f : splitCommaList(t)) write.protectedInputs.push_back(f);
  io::writeTextFile(a.output, curveModelsToJson(models), write);
  if (finishReport(report, a.json, start))
    std::cout << "learned " << models.size() << " curve model(s) from " << meshes.size() << " annotated livers to "
              << a.output << "\n";
  return Success;
}

} // namespace

void addCurveModelCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("curve-model",
                                 "Learn where a named curve (e.g. the falciform ligament) lies on a liver surface from "
                                 "livers on which it is marked: a model for project --refine-curves");
  auto a = std::make_shared<CurveModelArgs>();
  cmd->add_option("--annotated", a->annotated,
                  "MESH,CURVES of an annotated liver (repeat for each): its surface and its curves (.mrk.json)")
      ->required();
  cmd->add_option("--curve", a->curves, "Name of a curve to learn (repeat; each annotated liver needs it)")->required();
  cmd->add_option("--output", a->output, "The model file (.json)")->required();
  cmd->add_option("--positive-radius", a->training.positiveRadius, "mm: vertices this near the curve are on it")
      ->capture_default_str();
  cmd->add_option("--corridor", a->training.corridorRadius, "mm: the others within this distance are the negatives")
      ->capture_default_str();
  cmd->add_option("--boosted-rounds", a->training.boostedRounds,
                  "Boosted trees instead of the logistic model: this many (0: logistic)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--tree-depth", a->training.treeDepth, "Depth of each boosted tree (1: stumps)")
      ->check(CLI::Range(1, 6))
      ->capture_default_str();
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("curve-model", [&] { return runCurveModel(*a); }); });
}

} // namespace hepatica::cli
