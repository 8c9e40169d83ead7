// hepatica-cli landmarks: the automatic landmark proposal of the Landmarks
// module (landmarks/LandmarkProposal.h, docs/landmarks.md) on a surface
// file, written as a point list that `map` and `register` read; with
// --compare, how far each proposal is from a hand-placed landmark.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <vtkPolyData.h>

#include "CliSupport.h"
#include "io/IOCommon.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "landmarks/LandmarkProposal.h"
#include "landmarks/PathLandmarks.h"
#include "landmarks/SurfaceLandmarks.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"

namespace hepatica::cli {

namespace {

struct LandmarksArgs {
  std::string mesh, output, templateName = "hepatectomy-11", compare, json, frame = "auto", frameWith;
  std::vector<std::string> paths; // resection-path curves (.mrk.json), e.g. from `hepatica-cli resection`
  bool principalAxes = false, quiet = false;
};

/// A built-in template id, else a template file.
LandmarkTemplate templateNamed(const std::string& name) {
  if (auto t = builtInLandmarkTemplate(name)) return *t;
  if (std::filesystem::exists(name)) return loadLandmarkTemplate(name);
  std::string ids;
  for (const auto& t : builtInLandmarkTemplates()) ids += (ids.empty() ? "" : ", ") + t.id;
  throw BadInputError("--template " + name + ": neither a built-in template (" + ids + ") nor a template file");
}

ProposalFrame requestedFrame(const LandmarksArgs& a) {
  if (a.principalAxes) return ProposalFrame::PrincipalAxes;
  try {
    return proposalFrameFromString(a.frame);
  } catch (const std::invalid_argument& e) {
    throw BadInputError("--frame: " + std::string(e.what()));
  }
}

/// The proposals as placed (Defined) landmarks bound to their triangles;
/// landmarks without a proposal stay Undefined, which map/register skip.
vtkSmartPointer<MarkupsNode> landmarkList(const LandmarkTemplate& t, const std::vector<LandmarkProposal>& proposals,
                                          const std::string& name) {
  auto node = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
  node->setName(name);
  applyTemplate(*node, t);
  for (const auto& p : proposals) {
    const int i = node->pointIndexByLabel(p.label);
    if (!p.valid() || i < 0) continue;
    node->setPointPosition(i, p.point.position);
    node->setPointStatus(i, PositionStatus::Defined);
    setSurfaceBinding(*node, i, p.point);
  }
  return node;
}

/// Every curve of the files (markup name = path name: LHV, MHV, RHV, LPV, RPV).
std::vector<SurfaceCurve> readPaths(const std::vector<std::string>& files) {
  std::vector<SurfaceCurve> paths;
  for (const std::string& f : files) {
    const auto nodes = io::readMarkups(f);
    if (nodes.empty()) throw io::IOError(f, "no markups in the file");
    for (const auto& n : nodes) {
      try {
        paths.push_back(curveFromMarkups(*n));
      } catch (const std::invalid_argument& e) {
        throw io::IOError(f, e.what());
      }
    }
  }
  return paths;
}

nlohmann::json proposalJson(const std::vector<LandmarkProposal>& proposals) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : proposals) {
    nlohmann::json e = {{"label", p.label}, {"name", p.name}, {"proposed", p.valid()}};
    if (p.valid()) e["position"] = {p.point.position[0], p.point.position[1], p.point.position[2]}, e["vertex"] = p.vertex;
    if (!p.note.empty()) e["note"] = p.note;
    list.push_back(e);
  }
  return list;
}

int runLandmarks(const LandmarksArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  const LandmarkTemplate t = templateNamed(a.templateName);
  vtkSmartPointer<vtkPolyData> surface = io::readModel(a.mesh)->polyData();
  if (!surface || surface->GetNumberOfPolys() == 0) throw io::IOError(a.mesh, "no triangles to place landmarks on");
  StderrProgress progress("landmarks", a.quiet);
  ProposalOptions options;
  vtkSmartPointer<vtkPolyData> other;
  if (!a.frameWith.empty()) {
    other = io::readModel(a.frameWith)->polyData();
    if (!other || other->GetNumberOfPolys() == 0) throw io::IOError(a.frameWith, "no triangles to choose a frame from");
  }
  const FrameChoice frame = other ? choosePairFrame(surface, other, requestedFrame(a)) : chooseProposalFrame(surface, requestedFrame(a));
  options.frame = frame.frame;
  auto proposals = proposeLandmarks(surface, t, options, progress.progress());
  PathLandmarkOptions onPaths;
  onPaths.frame = options.frame; // the path rules' sides in the proposals' frame
  const int fromPaths = a.paths.empty() ? 0 : placeOnResectionPaths(proposals, surface, t, readPaths(a.paths), onPaths);
  const std::string stem = std::filesystem::path(a.mesh).stem().string();
  auto node = landmarkList(t, proposals, stem + " landmarks");
  io::WriteOptions write;
  write.protectedInputs = {a.mesh};
  io::writeMarkups(std::vector<MarkupsNode*>{node.Get()}, a.output, write);

  nlohmann::json report = {{"mesh", a.mesh}, {"output", a.output}, {"template", t.id},
                           {"frame", toString(options.frame)}, {"landmarks", proposalJson(proposals)}};
  if (!frame.reason.empty()) report["frame_reason"] = frame.reason;
  if (!a.frameWith.empty()) report["frame_with"] = a.frameWith;
  int proposed = 0;
  for (const auto& p : proposals) proposed += p.valid();
  report["proposed"] = proposed;
  if (!a.paths.empty()) report["from_paths"] = fromPaths;
  if (!a.compare.empty()) {
    const auto hand = io::readMarkups(a.compare);
    if (hand.empty()) throw io::IOError(a.compare, "no markups in the file");
    nlohmann::json d = nlohmann::json::object();
    double sum = 0;
    const auto distances = proposalDistances(proposals, *hand.front());
    for (const auto& pd : distances) d[pd.label] = pd.distance, sum += pd.distance;
    if (distances.empty())
      throw BadInputError(a.compare + ": no placed landmark shares a label with the template " + t.id);
    report["distance_to_placed_mm"] = d;
    report["distance_to_placed_mean_mm"] = sum / double(distances.size());
  }
  if (finishReport(report, a.json, start)) {
    std::cout << proposed << " of " << t.landmarks.size() << " landmarks of " << t.id << " proposed on " << a.mesh
              << " (" << toString(options.frame) << " frame" << (frame.reason.empty() ? "" : ": " + frame.reason)
              << "); wrote " << a.output << "\n";
    for (const auto& p : proposals)
      if (!p.note.empty()) std::cout << "  " << p.label << " (" << p.name << "): " << p.note << "\n";
    if (report.contains("distance_to_placed_mean_mm"))
      std::cout << "mean distance to the placed landmarks: " << report["distance_to_placed_mean_mm"].get<double>()
                << " mm\n";
  }
  return Success;
}

} // namespace

void addLandmarksCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("landmarks", "Propose a template's landmarks on a surface (as the Landmarks module "
                                              "does) and write them as a point list for map/register");
  auto a = std::make_shared<LandmarksArgs>();
  cmd->add_option("--mesh", a->mesh, "Surface mesh (.vtk .vtp .stl .obj .ply), ideally the prepared one")->required();
  cmd->add_option("--output", a->output, "Landmark point list to write (.mrk.json or .csv)")->required();
  cmd->add_option("--template", a->templateName,
                  "Built-in template (hepatectomy-11, shape-model-11) or a template file")
      ->capture_default_str();
  cmd->add_option("--frame", a->frame,
                  "Frame the rules read the surface in: patient (the file's axes are L, P, S: surfaces from CT), "
                  "shape (estimated from the liver's shape: the same proposals however the mesh is turned), "
                  "principal-axes, or auto (patient unless the shape shows the file's axes are not the patient's)")
      ->capture_default_str();
  cmd->add_flag("--principal-axes", a->principalAxes, "Same as --frame principal-axes");
  cmd->add_option("--frame-with", a->frameWith,
                  "The other liver of a pair (a surface mesh): --frame auto then picks one frame for both (the shape "
                  "frame where auto would read the two differently); run landmarks on each with the other here");
  cmd->add_option("--paths", a->paths,
                  "Resection-path curves (.mrk.json, named LHV, MHV, RHV, LPV, RPV: the output of `resection`): the "
                  "template's landmarks defined on the paths (hepatectomy-11: 3-5, 7-11) are placed on them instead "
                  "of proposed from the surface alone")
      ->expected(1, -1);
  cmd->add_option("--compare", a->compare, "Hand-placed landmarks (.mrk.json/.csv): report each proposal's distance");
  cmd->add_option("--json", a->json, "Write a report as JSON ('-' = stdout)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("landmarks", [&] { return runLandmarks(*a); }); });
}

} // namespace hepatica::cli
