// hepatica-cli segment: the semi-automatic liver segmentation
// (docs/segmentation.md) from seed points, with per-stage timings, peak
// memory and the parameters used in an optional JSON report.
#include <chrono>
#include <fstream>
#include <future>
#include <iostream>

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "CliParse.h"
#include "CliSupport.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"

namespace hepatica::cli {

namespace {
using Clock = std::chrono::steady_clock;

struct SegmentArgs {
  std::string ct, seedsFile, output, surface, params, preset = "best", report;
  std::vector<std::string> seeds;
  int threads = 2;
  bool quiet = false;
};

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Peak resident set size of this process in MB (Linux reports ru_maxrss in kB).
double peakRssMB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

/// The preset, then the keys of the parameter file on top of it.
LiverSegmentationParameters parameters(const SegmentArgs& a) {
  if (a.preset != "best" && a.preset != "paper")
    throw BadInputError("--preset must be 'paper' or 'best', not '" + a.preset + "'");
  LiverSegmentationParameters p =
      a.preset == "paper" ? LiverSegmentationParameters::paper() : LiverSegmentationParameters::best();
  p.threads = a.threads;
  p.computeSurface = !a.surface.empty();
  if (a.params.empty()) return p;
  std::ifstream in(a.params);
  if (!in) throw BadInputError("cannot read the parameter file " + a.params);
  nlohmann::json patch;
  try {
    patch = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(a.params + " is not valid JSON: " + e.what());
  }
  if (!patch.is_object()) throw BadInputError(a.params + ": segmentation parameters must be a JSON object");
  return withParameterPatch(p, patch);
}

std::vector<Vec3> seedPoints(const SegmentArgs& a) {
  std::vector<Vec3> out;
  if (!a.seedsFile.empty())
    for (const auto& node : io::readMarkups(a.seedsFile))
      for (const auto& cp : node->points())
        if (cp.status == PositionStatus::Defined) out.push_back(cp.position);
  for (const auto& s : a.seeds) {
    const auto v = parseTriple<double>(s, "--seed");
    out.push_back({v[0], v[1], v[2]});
  }
  if (out.empty()) throw BadInputError("no seeds: give --seeds FILE.mrk.json or --seed X,Y,Z (LPS mm)");
  return out;
}

void writeOutputs(const SegmentArgs& a, const VolumeNode& ct, const LiverSegmentationResult& r) {
  io::WriteOptions w;
  w.protectedInputs = {a.ct};
  auto writeSurface = [&] {
    auto model = vtkSmartPointer<ModelNode>::New();
    model->setName("Liver");
    model->setPolyData(r.surface);
    io::writeModel(*model, a.surface, w);
  };
  // The two files are independent: with a second thread the surface is
  // written while the segmentation is built and deflated.
  const bool withSurface = !a.surface.empty() && r.surface;
  std::future<void> surface;
  if (withSurface && resolveThreads(a.threads) > 1) surface = std::async(std::launch::async, writeSurface);
  io::writeSegmentation(*liverSegmentationNode(ct, r.mask), a.output, w);
  if (surface.valid()) surface.get();
  else if (withSurface) writeSurface();
}

nlohmann::json report(const SegmentArgs& a, const LiverSegmentationParameters& p, const LiverSegmentationResult& r,
                      const std::vector<Vec3>& seeds, double readS, double writeS, double totalS) {
  nlohmann::json j = r.report();
  j["timings"].insert(j["timings"].begin(), nlohmann::json{{"stage", "read"}, {"seconds", readS}});
  j["timings"].push_back({{"stage", "write"}, {"seconds", writeS}});
  j["wallSeconds"] = totalS;
  j["peakMemoryMB"] = peakRssMB();
  j["preset"] = a.preset;
  j["parameters"] = p;
  j["seedsLPS"] = seeds;
  j["ct"] = a.ct;
  j["output"] = a.output;
  return j;
}

int runSegment(const SegmentArgs& a) {
  const auto t0 = Clock::now();
  const LiverSegmentationParameters p = parameters(a);
  const std::vector<Vec3> seeds = seedPoints(a);
  auto ct = io::readVolume(a.ct);
  const double readS = secondsSince(t0);
  StderrProgress progress("segment", a.quiet);
  const LiverSegmentationResult r = segmentLiver(*ct, seeds, p, progress.progress());
  const auto t1 = Clock::now();
  writeOutputs(a, *ct, r);
  const double writeS = secondsSince(t1);
  const double totalS = secondsSince(t0);
  if (!a.report.empty()) writeJson(report(a, p, r, seeds, readS, writeS, totalS), a.report);
  if (!a.quiet)
    std::cerr << "segment: wrote " << a.output << " (" << countNonZero(r.mask) << " liver voxels) in " << totalS
              << " s, peak memory " << peakRssMB() << " MB\n";
  return Success;
}
} // namespace

void addSegmentCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("segment", "Segment the liver of a CT from seed points (docs/segmentation.md)");
  auto a = std::make_shared<SegmentArgs>();
  cmd->add_option("--ct", a->ct, "CT volume in HU (.nrrd, .nii.gz, .mha, DICOM folder, ...)")->required();
  cmd->add_option("--seeds", a->seedsFile, "Seed points inside the liver (.mrk.json or .csv, LPS mm)");
  cmd->add_option("--seed", a->seeds, "An extra seed X,Y,Z in LPS mm (repeatable)");
  cmd->add_option("--output", a->output, "Liver segmentation to write (.seg.nrrd or a labelmap; liver = 1)")->required();
  cmd->add_option("--surface", a->surface, "Also write the liver surface (.vtk, .vtp, .stl, .ply, .obj)");
  cmd->add_option("--params", a->params, "JSON parameter file (keys override the preset)");
  cmd->add_option("--preset", a->preset, "paper | best")->capture_default_str();
  cmd->add_option("--report", a->report, "JSON report: per-stage timings, peak memory, parameters ('-' = stdout)");
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("segment", [&] { return runSegment(*a); }); });
}

} // namespace hepatica::cli
