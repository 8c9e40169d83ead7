// hepatica-cli register: registration of a source surface onto a target
// through landmark-aligned spherical maps, g = f2^-1 o f1 (docs/mapping.md).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "CliParse.h"
#include "CliSupport.h"
#include "MeshInputErrors.h"
#include "io/ModelIO.h"
#include "mapping/FlashMap.h"
#include "mapping/MapQualityPlot.h"
#include "mapping/MappingPipeline.h"
#include "mapping/SphericalConformalMap.h"
#include "mapping/SphericalRegistration.h"
#include "plot/FigureFile.h"
#include "scene/ModelNode.h"

namespace hepatica::cli {

namespace {

namespace fs = std::filesystem;

struct RegisterArgs {
  std::string source, sourceLandmarks, target, targetLandmarks, outputDir, subset, json;
  double gamma = 10.0;
  bool quiet = false, plots = false;
};

void writePoly(vtkPolyData* poly, const fs::path& path) {
  auto node = vtkSmartPointer<ModelNode>::Take(ModelNode::New());
  node->setName(path.stem().string());
  node->setPolyData(poly);
  io::writeModel(*node, path.string());
}

Matrix3Xr rowsOf(const Matrix3Xr& S, const std::vector<int>& ids) {
  Matrix3Xr out(Eigen::Index(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) out.row(Eigen::Index(i)) = S.row(ids[i]);
  return out;
}

MappingMesh readAndReport(const std::string& path, const char* role) {
  MappingMesh m = readPreparedMappingMesh(path);
  for (const auto& c : m.conversion.changes)
    std::cerr << "register: " << role << " " << path << " needed cleaning (" << c << "); working on the cleaned mesh\n";
  return m;
}

nlohmann::json registrationJson(const RegistrationResult& r) {
  const Eigen::VectorXd disp = r.displacement.rowwise().norm();
  return {{"distance_to_target_mean", r.distanceToTarget.cwiseAbs().mean()},
          {"distance_to_target_max", r.distanceToTarget.cwiseAbs().maxCoeff()},
          {"displacement_mean", disp.mean()},
          {"displacement_max", disp.maxCoeff()},
          {"unlocated_vertices", r.inexact}};
}

int runRegister(const RegisterArgs& a, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  MappingMesh source = readAndReport(a.source, "source"), target = readAndReport(a.target, "target");
  const LandmarkPairs pairs =
      matchLandmarks(readLandmarkFile(a.sourceLandmarks), readLandmarkFile(a.targetLandmarks), splitCommaList(a.subset));
  std::vector<std::string> warnings;
  const std::vector<int> lmSource = landmarkVertices(source.mesh, pairs.source, pairs.labels, warnings);
  const std::vector<int> lmTarget = landmarkVertices(target.mesh, pairs.target, pairs.labels, warnings);
  for (const auto& w : warnings) std::cerr << "register: warning: " << w << "\n";

  Progress p1 = progress.sub(0.0, 0.25), p2 = progress.sub(0.25, 0.5), p3 = progress.sub(0.5, 0.8);
  const SphericalConformalResult s1 = namingMesh(a.source, [&] { return sphericalConformalMap(source.mesh, {}, p1); });
  const SphericalConformalResult s2 = namingMesh(a.target, [&] { return sphericalConformalMap(target.mesh, {}, p2); });
  FlashOptions fo;
  fo.gamma = a.gamma;
  const FlashResult f =
      namingMesh(a.source, [&] { return flashMap(source.mesh, s1.sphere, lmSource, rowsOf(s2.sphere, lmTarget), fo, p3); });
  for (const auto& n : f.notes) std::cerr << "register: note: " << n << "\n";
  for (const auto& w : f.warnings) std::cerr << "register: warning: " << w << "\n";
  warnings.insert(warnings.end(), f.warnings.begin(), f.warnings.end());
  progress.report(0.8, "registering through the sphere");
  const SphericalCorrespondence correspondence(target.mesh, s2.sphere);
  const RegistrationResult reg = registerThroughSphere(source.mesh, f.sphere, correspondence);

  fs::create_directories(a.outputDir);
  const MapQuality q1 = evaluateMap(source.mesh, f.sphere), q2 = evaluateMap(target.mesh, s2.sphere);
  writePoly(sphereMesh(source, f.sphere, q1), fs::path(a.outputDir) / "source_sphere.vtp");
  writePoly(sphereMesh(target, s2.sphere, q2), fs::path(a.outputDir) / "target_sphere.vtp");
  writePoly(registeredPolyData(source.mesh, reg), fs::path(a.outputDir) / "registered_source.vtp");

  nlohmann::json report = qualityJson(source.mesh, q1);
  report["source"] = a.source;
  report["target"] = a.target;
  report["target_map"] = qualityJson(target.mesh, q2);
  report["source_repairs"] = source.conversion.changes;
  report["target_repairs"] = target.conversion.changes;
  report["landmarks"] = pairs.labels;
  report["gamma"] = a.gamma;
  report["landmark_mismatch_before"] = f.before.mean;
  report["landmark_mismatch_after"] = f.after.mean;
  report["landmark_mismatch_after_max"] = f.after.max;
  report["sphere_mean_edge_length"] = f.after.meanEdgeLength;
  report["flash_iterations"] = f.iterations;
  report["exact_landmarks"] = f.exactLandmarks;
  report["closest_fold_free"] = f.closestFoldFree;
  report["unmet_landmarks"] = unmetJson(f, pairs.labels);
  report["flash_repair"] = f.repair;
  report["left_out_landmarks"] = leftOutJson(f, pairs.labels);
  report["harmonic_flips"] = s1.harmonicFlips;
  report["raised_edge_weights"] = s1.raisedEdgeWeights;
  report["target_map"]["harmonic_flips"] = s2.harmonicFlips;
  report["target_map"]["raised_edge_weights"] = s2.raisedEdgeWeights;
  report["registration"] = registrationJson(reg);
  report["warnings"] = warnings;
  report["outputs"] = {"source_sphere.vtp", "target_sphere.vtp", "registered_source.vtp", "report.json"};
  if (a.plots) {
    const plot::Figure figure = angleDistortionFigure({{"source (aligned)", q1}, {"target", q2}});
    for (const char* name : {"angle_distortion.png", "angle_distortion.svg"}) {
      plot::writeFigure(figure, (fs::path(a.outputDir) / name).string());
      report["outputs"].push_back(name);
    }
  }
  finishReport(report, (fs::path(a.outputDir) / "report.json").string(), start);
  if (!a.json.empty()) writeJson(report, a.json);
  progress.report(1.0, "done");
  if (!a.quiet)
    std::cerr << "register: " << pairs.labels.size() << " landmarks, mismatch " << f.before.mean << " -> " << f.after.mean
              << " on the sphere, " << q1.flippedTriangles << " flipped triangles; wrote " << a.outputDir << "\n";
  return Success;
}

} // namespace

void addRegisterCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("register", "Register a source surface onto a target through landmark-aligned spherical maps");
  auto a = std::make_shared<RegisterArgs>();
  cmd->add_option("--source", a->source, "Source surface (closed genus 0)")->required();
  cmd->add_option("--source-landmarks", a->sourceLandmarks, "Source landmarks (.mrk.json or .csv)")->required();
  cmd->add_option("--target", a->target, "Target surface (closed genus 0)")->required();
  cmd->add_option("--target-landmarks", a->targetLandmarks, "Target landmarks, matched to the source's by label")->required();
  cmd->add_option("--output-dir", a->outputDir, "Gets source_sphere.vtp, target_sphere.vtp, registered_source.vtp, report.json")
      ->required();
  cmd->add_option("--landmark-subset", a->subset, "Comma-separated labels (or 1-based positions), e.g. 1,2,3,4,10");
  cmd->add_option("--gamma", a->gamma, "Landmark weight of the aligned map (eq. 13)")->capture_default_str();
  cmd->add_option("--json", a->json, "Also write the report here ('-' for stdout)");
  cmd->add_flag("--plots", a->plots, "Also write angle_distortion.png and .svg (histograms of both maps) into DIR");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] {
    exitCode = runGuarded("register", [&] {
      StderrProgress progress("register", a->quiet);
      return runRegister(*a, progress.progress());
    });
  });
}

} // namespace hepatica::cli
