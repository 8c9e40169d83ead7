// hepatica-cli learn-landmarks: points annotated on other livers (e.g. along
// their falciform ligament) carried onto a new liver through each one's
// landmark-aligned spherical correspondence and fused (geometric median):
// a landmark proposal learned from annotated livers (docs/landmarks.md,
// resection/projection/AnnotationTransfer.h).
#include <chrono>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "CliParse.h"
#include "CliSupport.h"
#include "mapping/MappingPipeline.h"
#include "resection/projection/AnnotationTransfer.h"

namespace hepatica::cli {

namespace {

struct LearnArgs {
  std::string liver, landmarks, output, json;
  std::vector<std::string> annotated; // each "MESH,LANDMARKS,POINTS"
  std::string subset;
  double gamma = 1.0;
  bool withLandmarks = false, quiet = false;
};

struct AnnotatedFiles {
  std::string mesh, landmarks, points;
};

AnnotatedFiles parseAnnotated(const std::string& text) {
  const std::vector<std::string> parts = splitCommaList(text);
  if (parts.size() != 3)
    throw BadInputError("--annotated " + text + ": needs MESH,LANDMARKS,POINTS (three files, comma-separated)");
  return {parts[0], parts[1], parts[2]};
}

/// The annotated points of `file` in the order of `labels` (the first annotated liver's).
std::vector<Vec3> pointsByLabel(const LabeledPoints& p, const std::vector<std::string>& labels, const std::string& file) {
  std::vector<Vec3> out;
  for (const std::string& l : labels) {
    const auto it = std::find(p.labels.begin(), p.labels.end(), l);
    if (it == p.labels.end()) throw BadInputError(file + ": no annotated point labelled '" + l + "' (the first annotated liver has it)");
    const Eigen::Index i = it - p.labels.begin();
    out.push_back({p.points(i, 0), p.points(i, 1), p.points(i, 2)});
  }
  if (p.labels.size() != labels.size())
    throw BadInputError(file + ": " + std::to_string(p.labels.size()) + " annotated points, the first annotated liver has " +
                        std::to_string(labels.size()) + " (the same labels are needed on every annotated liver)");
  return out;
}

int runLearn(const LearnArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("learn-landmarks", a.quiet);
  if (a.annotated.empty()) throw BadInputError("--annotated: give at least one annotated liver");
  std::vector<AnnotatedFiles> files;
  for (const std::string& t : a.annotated) files.push_back(parseAnnotated(t));
  const std::vector<std::string> subset = a.subset.empty() ? std::vector<std::string>{} : splitCommaList(a.subset);
  const double share = 1.0 / double(files.size() + 1);
  Progress p0 = progress.progress().sub(0.0, share);
  const MappingMesh liverMesh = readMappingMesh(a.liver);
  const MappedLiver liver = mapLiver(liverMesh.mesh, p0, a.liver);
  const LabeledPoints own = readLandmarkFile(a.landmarks);
  std::vector<std::string> labels, warnings;
  AnnotationTransfer all;
  for (size_t i = 0; i < files.size(); ++i) {
    const AnnotatedFiles& f = files[i];
    Progress pi = progress.progress().sub(share * double(i + 1), share * double(i + 2));
    const LabeledPoints pts = readLandmarkFile(f.points);
    if (pts.labels.empty()) throw BadInputError(f.points + ": no annotated points");
    if (i == 0) labels = pts.labels;
    const std::vector<Vec3> points = pointsByLabel(pts, labels, f.points);
    const MappingMesh mesh = readMappingMesh(f.mesh);
    LandmarkPairs pairs;
    try {
      pairs = matchLandmarks(own, readLandmarkFile(f.landmarks), subset);
    } catch (const std::invalid_argument& e) {
      throw BadInputError(a.landmarks + " / " + f.landmarks + ": " + e.what());
    }
    const std::vector<int> lmNew = landmarkVertices(liver.mesh, pairs.source, pairs.labels, warnings);
    const std::vector<int> lmAnnotated = landmarkVertices(mesh.mesh, pairs.target, pairs.labels, warnings);
    const MappedLiver annotated = mapLiver(mesh.mesh, pi, f.mesh);
    AlignmentOptions align;
    align.gamma = a.gamma;
    const AnnotationTransfer one = transferAnnotations(liver, lmNew, {{&annotated, lmAnnotated, points, f.mesh}}, align);
    all.perAtlas.push_back(one.perAtlas.front());
    all.failures.insert(all.failures.end(), one.failures.begin(), one.failures.end());
  }
  std::vector<FusedPoint> fused;
  try {
    fused = fuseTransfers(liver.mesh, all);
  } catch (const std::invalid_argument& e) {
    throw BadInputError(std::string(e.what()) + ": " + (all.failures.empty() ? "" : all.failures.front()));
  }
  std::vector<std::string> outLabels;
  std::vector<Vec3> outPoints;
  if (a.withLandmarks)
    for (Eigen::Index i = 0; i < own.points.rows(); ++i)
      outLabels.push_back(own.labels[size_t(i)]), outPoints.push_back({own.points(i, 0), own.points(i, 1), own.points(i, 2)});
  nlohmann::json report = {{"annotated_livers", files.size()}, {"failures", all.failures}, {"warnings", warnings}};
  report["points"] = nlohmann::json::array();
  for (size_t k = 0; k < fused.size(); ++k) {
    const FusedPoint& f = fused[k];
    const Vec3 v{liver.mesh.V(f.vertex, 0), liver.mesh.V(f.vertex, 1), liver.mesh.V(f.vertex, 2)};
    outLabels.push_back(labels[k]), outPoints.push_back(v);
    report["points"].push_back({{"label", labels[k]}, {"position", {v[0], v[1], v[2]}}, {"vertex", f.vertex},
                                {"spread_mm", f.spread}, {"votes", f.votes}});
  }
  Matrix3Xr m(Eigen::Index(outPoints.size()), 3);
  for (size_t i = 0; i < outPoints.size(); ++i) m.row(Eigen::Index(i)) << outPoints[i][0], outPoints[i][1], outPoints[i][2];
  writeLandmarkFile(a.output, "learned landmarks", outLabels, m);
  const bool summary = finishReport(report, a.json, start);
  for (const std::string& w : all.failures) std::cerr << "learn-landmarks: warning: alignment failed: " << w << "\n";
  for (const std::string& w : warnings) std::cerr << "learn-landmarks: warning: " << w << "\n";
  if (summary) {
    std::cout << "learned " << fused.size() << " landmarks from " << files.size() - all.failures.size() << " of "
              << files.size() << " annotated livers to " << a.output << "\n";
    for (size_t k = 0; k < fused.size(); ++k)
      std::cout << "  " << labels[k] << ": spread " << fused[k].spread << " mm, " << fused[k].votes << " votes\n";
  }
  return Success;
}

} // namespace

void addLearnLandmarksCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("learn-landmarks",
                                 "Landmarks learned from annotated livers: their annotated points carried onto a new liver "
                                 "through landmark-aligned spherical maps and fused (geometric median)");
  auto a = std::make_shared<LearnArgs>();
  cmd->add_option("--liver", a->liver, "The new liver's surface (closed, genus 0)")->required();
  cmd->add_option("--landmarks", a->landmarks, "Its landmarks for the alignment (.mrk.json or .csv), matched by label")
      ->required();
  cmd->add_option("--annotated", a->annotated,
                  "MESH,LANDMARKS,POINTS of an annotated liver (repeat for each): its surface, its alignment landmarks, "
                  "the points to learn (same labels on every annotated liver)")
      ->required();
  cmd->add_option("--output", a->output, "The learned points (.mrk.json point list, labels of the annotated points)")
      ->required();
  cmd->add_flag("--with-landmarks", a->withLandmarks,
                "Write the liver's own landmarks before the learned points (a file for project --source-landmarks)");
  cmd->add_option("--landmark-subset", a->subset, "Comma-separated labels used for the alignment (default: all shared)");
  cmd->add_option("--gamma", a->gamma, "FLASH landmark weight (1: on real livers 10 often cannot unfold, docs/resection.md)")
      ->capture_default_str();
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("learn-landmarks", [&] { return runLearn(*a); }); });
}

} // namespace hepatica::cli
