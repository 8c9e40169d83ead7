// hepatica-cli demo: every pipeline available so far, on the built-in
// synthetic CT, with its results and a short report.
#include <chrono>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <vtkMassProperties.h>
#include <vtkNew.h>

#include "CliParse.h"
#include "CliSupport.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SceneBundle.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "mesh/LabelSurface.h"
#include "mesh/MeshTopology.h"
#include "phantom/AbdominalPhantom.h"
#include "phantom/PhantomScene.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica::cli {

namespace {
namespace fs = std::filesystem;

struct DemoArgs {
  std::string output = "demo-output";
  std::string size;
  uint64_t seed = 1;
  bool quiet = false;
};

class Stopwatch {
public:
  double lap() {
    auto now = std::chrono::steady_clock::now();
    double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

int runDemo(const DemoArgs& a) {
  fs::create_directories(a.output);
  const fs::path out(a.output);
  StderrProgress printer("demo", a.quiet);
  Progress& progress = printer.progress();
  nlohmann::json report;
  Stopwatch clock;

  PhantomOptions options;
  options.seed = a.seed;
  if (!a.size.empty()) options.size = parseTriple<int>(a.size, "--size");
  Progress phantomProgress = progress.sub(0.0, 0.6);
  Phantom phantom = generatePhantom(options, phantomProgress);
  report["phantom"] = {{"size", options.size},
                       {"spacing", options.spacing},
                       {"seed", options.seed},
                       {"noise_sigma_hu", options.noiseSigma},
                       {"liver_volume_ml", phantom.liverVolumeML},
                       {"seconds", clock.lap()}};

  vtkNew<Scene> scene;
  addPhantomToScene(*scene, phantom);
  io::writeVolume(*phantom.ct, (out / "ct.nrrd").string());
  io::writeSegmentation(*phantom.liverLabel, (out / "liver.seg.nrrd").string());
  io::writeMarkups(std::vector<vtkSmartPointer<MarkupsNode>>{phantomSeedsNode(phantom)}, (out / "seeds.mrk.json").string());
  report["files_seconds"] = clock.lap();

  progress.report(0.7, "liver surface from the ground-truth label");
  const Segment& liver = phantom.liverLabel->segments().front();
  LabelSurfaceOptions surfaceOptions;
  surfaceOptions.targetVertices = 12000;
  auto surface = surfaceFromMask(phantom.liverLabel->segmentMask(liver.id), phantom.liverLabel->geometry(),
                                 surfaceOptions);
  auto* model = scene->addNew<ModelNode>("Liver surface");
  model->setPolyData(surface);
  model->ensureDisplayNode()->setColor(liver.color);
  io::writeModel(*model, (out / "liver-surface.vtp").string());
  MeshTopology topology = analyzeTopology(surface);
  vtkNew<vtkMassProperties> mass;
  mass->SetInputData(surface);
  mass->Update();
  report["surface"] = {{"vertices", surface->GetNumberOfPoints()},
                       {"triangles", topology.faces},
                       {"closed", topology.closed()},
                       {"genus", topology.genus()},
                       {"volume_ml", mass->GetVolume() / 1000.0},
                       {"seconds", clock.lap()}};

  progress.report(0.85, "saving the scene");
  io::saveScene(*scene, (out / "scene").string());
  report["scene"] = {{"path", (out / "scene").string()}, {"nodes", scene->nodeCount()}, {"seconds", clock.lap()}};
  writeJson(report, (out / "report.json").string());
  progress.report(1.0, "done");
  std::cout << report.dump(2) << "\n";
  return Success;
}
} // namespace

void addDemoCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("demo", "Run every available pipeline on the built-in demo case");
  auto a = std::make_shared<DemoArgs>();
  cmd->add_option("--output", a->output, "Folder for the results and report.json")->capture_default_str();
  cmd->add_option("--size", a->size, "Phantom size X,Y,Z (default: the phantom's default)");
  cmd->add_option("--seed", a->seed, "Phantom random seed")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("demo", [&] { return runDemo(*a); }); });
}

} // namespace hepatica::cli
