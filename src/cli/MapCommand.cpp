// hepatica-cli map: spherical conformal map of a closed genus-0 surface,
// optionally landmark-aligned (FLASH) to landmark positions on a sphere
// (docs/mapping.md).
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
#include "plot/FigureFile.h"
#include "scene/ModelNode.h"

namespace hepatica::cli {

namespace {

struct MapArgs {
  std::string mesh, output, landmarks, targetLandmarks, outputLandmarks, subset, json, distortionPlot;
  double gamma = 10.0;
  bool areaNormalization = false, quiet = false;
};

void writeSphere(const MappingMesh& m, const Matrix3Xr& sphere, const MapQuality& q, const std::string& path,
                 const std::vector<std::string>& inputs) {
  auto node = vtkSmartPointer<ModelNode>::Take(ModelNode::New());
  node->setName(std::filesystem::path(path).stem().string());
  node->setPolyData(sphereMesh(m, sphere, q));
  io::WriteOptions options;
  for (const auto& i : inputs)
    if (!i.empty()) options.protectedInputs.push_back(i);
  io::writeModel(*node, path, options);
}

std::string defaultLandmarkOutput(const std::string& output) {
  std::filesystem::path p(output);
  return (p.parent_path() / (p.stem().string() + ".landmarks.mrk.json")).string();
}

Matrix3Xr rowsOf(const Matrix3Xr& S, const std::vector<int>& ids) {
  Matrix3Xr out(Eigen::Index(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) out.row(Eigen::Index(i)) = S.row(ids[i]);
  return out;
}

int runMap(const MapArgs& a, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!a.targetLandmarks.empty() && a.landmarks.empty()) throw BadInputError("--target-landmarks needs --landmarks");
  MappingMesh m = readPreparedMappingMesh(a.mesh);
  nlohmann::json report;
  report["mesh"] = a.mesh;
  report["repairs"] = m.conversion.changes;
  for (const auto& c : m.conversion.changes)
    std::cerr << "map: " << a.mesh << " needed cleaning (" << c
              << "); working on the cleaned mesh, vertex order differs from the file\n";
  SphericalConformalOptions so;
  so.areaNormalization = a.areaNormalization && a.targetLandmarks.empty();
  Progress conformalProgress = progress.sub(0.0, a.targetLandmarks.empty() ? 0.9 : 0.4);
  SphericalConformalResult conformal = namingMesh(a.mesh, [&] { return sphericalConformalMap(m.mesh, so, conformalProgress); });
  for (const auto& n : conformal.notes) std::cerr << "map: note: " << n << "\n";
  Matrix3Xr sphere = conformal.sphere;
  report["landmark_mismatch_before"] = nullptr;
  report["landmark_mismatch_after"] = nullptr;
  if (!a.landmarks.empty()) {
    LabeledPoints lm = readLandmarkFile(a.landmarks);
    std::vector<std::string> warnings;
    if (a.targetLandmarks.empty()) {
      // No target: report where the landmarks land on the sphere, for a later aligned map.
      const std::vector<int> ids = landmarkVertices(m.mesh, lm.points, lm.labels, warnings);
      const std::string out = a.outputLandmarks.empty() ? defaultLandmarkOutput(a.output) : a.outputLandmarks;
      writeLandmarkFile(out, "sphere landmarks", lm.labels, rowsOf(sphere, ids));
      report["sphere_landmarks"] = out;
    } else {
      LabeledPoints target = readLandmarkFile(a.targetLandmarks);
      const LandmarkPairs pairs = matchLandmarks(lm, target, splitCommaList(a.subset));
      const std::vector<int> ids = landmarkVertices(m.mesh, pairs.source, pairs.labels, warnings);
      FlashOptions fo;
      fo.gamma = a.gamma;
      Progress flashProgress = progress.sub(0.4, 0.9);
      const FlashResult f = namingMesh(a.mesh, [&] { return flashMap(m.mesh, sphere, ids, pairs.target, fo, flashProgress); });
      for (const auto& n : f.notes) std::cerr << "map: note: " << n << "\n";
      warnings.insert(warnings.end(), f.warnings.begin(), f.warnings.end());
      sphere = f.sphere;
      report["landmarks"] = pairs.labels;
      report["landmark_mismatch_before"] = f.before.mean;
      report["landmark_mismatch_after"] = f.after.mean;
      report["flash_iterations"] = f.iterations;
      report["exact_landmarks"] = f.exactLandmarks;
      report["closest_fold_free"] = f.closestFoldFree;
      report["unmet_landmarks"] = unmetJson(f, pairs.labels);
      report["flash_repair"] = f.repair;
      report["left_out_landmarks"] = leftOutJson(f, pairs.labels);
    }
    for (const auto& w : warnings) std::cerr << "map: warning: " << w << "\n";
    report["warnings"] = warnings;
  }
  const MapQuality q = evaluateMap(m.mesh, sphere);
  writeSphere(m, sphere, q, a.output, {a.mesh, a.landmarks, a.targetLandmarks});
  if (!a.distortionPlot.empty()) {
    plot::writeFigure(angleDistortionFigure({{std::filesystem::path(a.mesh).filename().string(), q}}), a.distortionPlot);
    report["distortion_plot"] = a.distortionPlot;
  }
  report.update(qualityJson(m.mesh, q));
  report["puncture_face"] = conformal.punctureFace;
  report["harmonic_flips"] = conformal.harmonicFlips;
  report["raised_edge_weights"] = conformal.raisedEdgeWeights;
  report["output"] = a.output;
  finishReport(report, a.json, start);
  progress.report(1.0, "done");
  if (!a.quiet)
    std::cerr << "map: " << m.mesh.vertexCount() << " vertices, mean angle distortion " << q.angleDistortionMean
              << " deg, " << q.flippedTriangles << " flipped triangles; wrote " << a.output << "\n";
  return Success;
}

} // namespace

void addMapCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("map", "Spherical conformal map of a closed genus-0 surface (optionally landmark-aligned)");
  auto a = std::make_shared<MapArgs>();
  cmd->add_option("--mesh", a->mesh, "Closed genus-0 surface mesh (.vtk, .vtp, .stl, .obj, .ply)")->required();
  cmd->add_option("--output", a->output, "Sphere mesh to write (same vertices and triangles, on the unit sphere)")->required();
  cmd->add_option("--landmarks", a->landmarks, "Landmarks on the mesh (.mrk.json or .csv), snapped to vertices");
  cmd->add_option("--target-landmarks", a->targetLandmarks,
                  "Target positions on the unit sphere (e.g. the --output-landmarks of another map), matched by label: "
                  "the map is then landmark-aligned (FLASH)");
  cmd->add_option("--output-landmarks", a->outputLandmarks,
                  "Where the landmarks' sphere positions go when no target is given (default OUTPUT.landmarks.mrk.json)");
  cmd->add_option("--landmark-subset", a->subset, "Comma-separated labels (or 1-based positions) of the landmarks to use");
  cmd->add_option("--gamma", a->gamma, "Landmark weight of the aligned map (eq. 13)")->capture_default_str();
  cmd->add_flag("--area-normalization", a->areaNormalization, "Möbius normalisation towards relative surface areas (without landmarks)");
  cmd->add_option("--json", a->json, "Write a JSON report here ('-' for stdout)");
  cmd->add_option("--distortion-plot", a->distortionPlot,
                  "Write the angle-distortion histogram here (.png or .svg, by the extension)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] {
    exitCode = runGuarded("map", [&] {
      StderrProgress progress("map", a->quiet);
      return runMap(*a, progress.progress());
    });
  });
}

} // namespace hepatica::cli
