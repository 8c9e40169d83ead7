// hepatica-cli atlas: a mean-shape atlas of several livers (group-wise
// registration through the sphere to a template, Procrustes-aligned
// corresponded vertices averaged and re-mapped; resection/projection/MeanShapeAtlas.h),
// usable as project --reference with its landmarks (docs/resection.md).
#include <chrono>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "CliParse.h"
#include "CliSupport.h"
#include "io/ModelIO.h"
#include "landmarks/LandmarkProposal.h"
#include "landmarks/LandmarkTemplate.h"
#include "mapping/MappingPipeline.h"
#include "resection/projection/MeanShapeAtlas.h"
#include "scene/ModelNode.h"

namespace hepatica::cli {

namespace {

struct AtlasArgs {
  std::vector<std::string> livers, landmarks, annotations;
  std::string output, outputLandmarks, outputAnnotations, json, templateLiver;
  int iterations = 2;
  double gamma = 1.0;
  bool rigid = false, quiet = false;
};

/// One input liver as read, or why it could not be used.
struct InputLiver {
  std::string path, reason;
  MappedLiver mapped;
  std::vector<int> landmarks;
};

/// The landmarks of `file` at `labels` (the template's), snapped to vertices; "" or the reason.
std::string landmarksByLabel(const LabeledPoints& p, const std::vector<std::string>& labels, const std::string& file,
                             InputLiver& l, std::vector<std::string>& warnings) {
  Matrix3Xr pts(Eigen::Index(labels.size()), 3);
  for (size_t k = 0; k < labels.size(); ++k) {
    const auto it = std::find(p.labels.begin(), p.labels.end(), labels[k]);
    if (it == p.labels.end()) return file + ": no landmark labelled '" + labels[k] + "' (the template has it)";
    pts.row(Eigen::Index(k)) = p.points.row(it - p.labels.begin());
  }
  l.landmarks = landmarkVertices(l.mapped.mesh, pts, labels, warnings);
  return {};
}

std::vector<std::string> proposedLandmarks(InputLiver& l) {
  const auto tmpl = builtInLandmarkTemplate("shape-model-11");
  std::vector<std::string> labels;
  for (const LandmarkProposal& p : proposeLandmarks(toPolyData(l.mapped.mesh), *tmpl)) {
    if (!p.valid()) continue;
    labels.push_back(p.label);
    l.landmarks.push_back(p.vertex);
  }
  return labels;
}

/// Each atlas liver's annotated points in the order of the first annotated file's labels (empty: none or a
/// missing label, with a warning), fused on the atlas through the livers' final alignments.
std::vector<FusedPoint> fuseAnnotations(const AtlasArgs& a, const MeanShapeAtlas& atlas, const std::vector<size_t>& inputOf,
                                        std::vector<std::string>& labels, std::vector<std::string>& warnings) {
  std::vector<std::vector<Vec3>> points;
  for (size_t k = 0; k < inputOf.size(); ++k) {
    const std::string& file = a.annotations[inputOf[k]];
    const LabeledPoints p = readLandmarkFile(file);
    if (labels.empty()) labels = p.labels;
    std::vector<Vec3> own;
    for (const std::string& l : labels) {
      const auto it = std::find(p.labels.begin(), p.labels.end(), l);
      if (it == p.labels.end()) {
        warnings.push_back(file + ": no annotated point labelled '" + l + "': its annotations are left out");
        own.clear();
        break;
      }
      const Eigen::Index i = it - p.labels.begin();
      own.push_back({p.points(i, 0), p.points(i, 1), p.points(i, 2)});
    }
    points.push_back(own);
  }
  if (labels.empty()) throw BadInputError("--annotations: no annotated points in " + a.annotations.front());
  try {
    return fuseTransfers(atlas.atlas.mesh, annotationsOntoAtlas(atlas, points));
  } catch (const std::invalid_argument& e) {
    throw BadInputError(std::string("--annotations: ") + e.what());
  }
}

size_t templateOf(const AtlasArgs& a, const std::vector<InputLiver>& in, const std::vector<size_t>& usable) {
  if (!a.templateLiver.empty()) {
    for (size_t k = 0; k < usable.size(); ++k)
      if (in[usable[k]].path == a.templateLiver) return k;
    throw BadInputError("--template " + a.templateLiver + ": not one of the usable --livers");
  }
  std::vector<const TriMesh*> meshes;
  for (size_t i : usable) meshes.push_back(&in[i].mapped.mesh);
  return shapeMedoid(meshes);
}

int runAtlas(const AtlasArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  StderrProgress progress("atlas", a.quiet);
  if (a.livers.size() < 2) throw BadInputError("--livers: give at least two livers");
  if (!a.landmarks.empty() && a.landmarks.size() != a.livers.size())
    throw BadInputError("--landmarks: " + std::to_string(a.landmarks.size()) + " files for " +
                        std::to_string(a.livers.size()) + " livers (one per liver, in the same order)");
  if (!a.annotations.empty() && a.annotations.size() != a.livers.size())
    throw BadInputError("--annotations: " + std::to_string(a.annotations.size()) + " files for " +
                        std::to_string(a.livers.size()) + " livers (one per liver, in the same order)");
  if (a.annotations.empty() != a.outputAnnotations.empty())
    throw BadInputError("--annotations and --output-annotations go together");
  if (a.iterations < 1) throw BadInputError("--iterations " + std::to_string(a.iterations) + ": at least 1");
  Progress reading = progress.progress().sub(0.0, 0.2);
  std::vector<InputLiver> in(a.livers.size());
  std::vector<std::string> warnings;
  for (size_t i = 0; i < in.size(); ++i) {
    in[i].path = a.livers[i];
    reading.report(double(i) / double(in.size()), "mapping " + a.livers[i]);
    try {
      in[i].mapped = mapLiver(readPreparedMappingMesh(a.livers[i]).mesh, noProgress(), a.livers[i]);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      in[i].reason = e.what(); // one unusable liver leaves the others' atlas
    }
  }
  std::vector<size_t> usable;
  for (size_t i = 0; i < in.size(); ++i)
    if (in[i].reason.empty()) usable.push_back(i);
  if (usable.size() < 2) {
    std::string why;
    for (const InputLiver& l : in)
      if (!l.reason.empty()) why += "; " + l.reason;
    throw BadInputError("fewer than two of the --livers could be mapped" + why);
  }
  const size_t tmplK = templateOf(a, in, usable);
  InputLiver& tmpl = in[usable[tmplK]];

  std::vector<std::string> labels;
  if (a.landmarks.empty()) {
    labels = proposedLandmarks(tmpl);
    for (size_t i : usable) {
      if (&in[i] == &tmpl) continue;
      std::vector<std::string> own = proposedLandmarks(in[i]);
      if (own != labels) in[i].reason = in[i].path + ": the proposals miss some of the template's landmarks";
    }
  } else {
    const LabeledPoints t = readLandmarkFile(a.landmarks[usable[tmplK]]);
    if (t.labels.empty()) throw BadInputError(a.landmarks[usable[tmplK]] + ": no landmarks (the template's file)");
    labels = t.labels;
    for (size_t i : usable) {
      const std::string why = landmarksByLabel(readLandmarkFile(a.landmarks[i]), labels, a.landmarks[i], in[i], warnings);
      if (!why.empty()) in[i].reason = why;
    }
  }
  if (labels.size() < 3) throw BadInputError("atlas: " + std::to_string(labels.size()) + " landmarks on the template, at least 3 are needed");

  std::vector<AtlasInput> inputs;
  std::vector<size_t> inputOf; // AtlasInput -> index in `in`
  size_t templateInput = 0;
  for (size_t i : usable) {
    if (!in[i].reason.empty()) continue;
    if (&in[i] == &tmpl) templateInput = inputs.size();
    inputs.push_back({&in[i].mapped, in[i].landmarks, in[i].path});
    inputOf.push_back(i);
  }
  AtlasOptions options;
  options.iterations = a.iterations;
  options.alignment.gamma = a.gamma;
  options.scaling = !a.rigid;
  Progress building = progress.progress().sub(0.2, 1.0);
  MeanShapeAtlas atlas;
  try {
    atlas = buildMeanShapeAtlas(inputs, templateInput, options, building);
  } catch (const std::invalid_argument& e) {
    throw BadInputError(e.what());
  }

  warnings.insert(warnings.end(), atlas.warnings.begin(), atlas.warnings.end());
  std::vector<std::string> annotationLabels;
  std::vector<FusedPoint> fused;
  if (!a.annotations.empty()) fused = fuseAnnotations(a, atlas, inputOf, annotationLabels, warnings);
  auto model = vtkSmartPointer<ModelNode>::Take(ModelNode::New());
  model->setName("mean-shape atlas");
  model->setPolyData(toPolyData(atlas.atlas.mesh));
  io::writeModel(*model, a.output);
  if (!a.outputLandmarks.empty()) {
    Matrix3Xr pts(Eigen::Index(labels.size()), 3);
    for (size_t k = 0; k < labels.size(); ++k) pts.row(Eigen::Index(k)) = atlas.atlas.mesh.V.row(atlas.landmarks[k]);
    writeLandmarkFile(a.outputLandmarks, "atlas landmarks", labels, pts);
  }

  if (!fused.empty()) {
    Matrix3Xr pts(Eigen::Index(fused.size()), 3);
    for (size_t k = 0; k < fused.size(); ++k) pts.row(Eigen::Index(k)) = atlas.atlas.mesh.V.row(fused[k].vertex);
    writeLandmarkFile(a.outputAnnotations, "annotations fused on the atlas", annotationLabels, pts);
  }
  nlohmann::json report = {{"template", tmpl.path}, {"iterations", atlas.iterations}, {"mean_change_mm", atlas.meanChange},
                           {"landmarks", labels}, {"vertices", atlas.atlas.mesh.vertexCount()},
                           {"scaling", !a.rigid}, {"gamma", a.gamma}, {"warnings", warnings}};
  report["livers"] = nlohmann::json::array();
  if (!fused.empty()) {
    report["annotations"] = nlohmann::json::array();
    for (size_t k = 0; k < fused.size(); ++k) {
      const auto v = atlas.atlas.mesh.V.row(fused[k].vertex);
      report["annotations"].push_back({{"label", annotationLabels[k]}, {"position", {v[0], v[1], v[2]}},
                                       {"vertex", fused[k].vertex}, {"spread_mm", fused[k].spread},
                                       {"votes", fused[k].votes}});
    }
  }
  int used = 0;
  for (size_t i = 0; i < in.size(); ++i) {
    nlohmann::json l = {{"file", in[i].path}, {"used", false}, {"reason", in[i].reason}};
    const auto it = std::find(inputOf.begin(), inputOf.end(), i);
    if (it != inputOf.end()) {
      const AtlasMember& m = atlas.members[size_t(it - inputOf.begin())];
      l["used"] = m.used, l["reason"] = m.reason;
      if (m.used) l["mean_distance_mm"] = m.meanDistance, l["rms_distance_mm"] = m.rmsDistance, l["scale"] = m.scale, ++used;
    }
    report["livers"].push_back(l);
  }
  report["used"] = used;
  report["refused"] = int(in.size()) - used;
  const bool summary = finishReport(report, a.json, start);
  for (const std::string& w : warnings) std::cerr << "atlas: warning: " << w << "\n";
  if (summary) {
    std::cout << "atlas of " << used << " of " << in.size() << " livers (template " << tmpl.path << ", "
              << atlas.iterations << " iterations) to " << a.output << "\n";
    for (const nlohmann::json& l : report["livers"]) {
      if (l["used"].get<bool>())
        std::cout << "  " << l["file"].get<std::string>() << ": " << l["mean_distance_mm"].get<double>() << " mm to the atlas\n";
      else
        std::cout << "  " << l["file"].get<std::string>() << ": refused: " << l["reason"].get<std::string>() << "\n";
    }
  }
  return Success;
}

} // namespace

void addAtlasCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("atlas",
                                 "Mean-shape atlas of several livers: each aligned to a template through the sphere, "
                                 "the corresponded vertices Procrustes-aligned and averaged, re-mapped, iterated");
  auto a = std::make_shared<AtlasArgs>();
  cmd->add_option("--livers", a->livers, "The livers' surfaces (closed, genus 0)")->required();
  cmd->add_option("--landmarks", a->landmarks,
                  "One landmark file per liver, same order (.mrk.json or .csv), matched by label to the template's "
                  "(default: the shape-model-11 proposals of each surface)");
  cmd->add_option("--output", a->output, "The atlas surface (.vtk, .vtp, .stl, .obj, .ply)")->required();
  cmd->add_option("--output-landmarks", a->outputLandmarks,
                  "The atlas's landmarks (.mrk.json), for project --reference-landmarks");
  cmd->add_option("--annotations", a->annotations,
                  "One file of annotated points per liver, same order (e.g. points along its ligament), matched by label "
                  "to the first: carried onto the atlas and fused (geometric median)");
  cmd->add_option("--output-annotations", a->outputAnnotations,
                  "The fused annotations on the atlas (.mrk.json; with the atlas and its landmarks an --annotated "
                  "liver of learn-landmarks)");
  cmd->add_option("--template", a->templateLiver, "The liver whose connectivity the atlas takes (default: the medoid by shape)");
  cmd->add_option("--iterations", a->iterations, "Align-average-remap rounds")->capture_default_str();
  cmd->add_option("--gamma", a->gamma, "FLASH landmark weight (1: on real livers 10 often cannot unfold)")
      ->capture_default_str();
  cmd->add_flag("--rigid", a->rigid, "Rigid Procrustes (the mean keeps the livers' mean size per axis) instead of similarity");
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("atlas", [&] { return runAtlas(*a); }); });
}

} // namespace hepatica::cli
