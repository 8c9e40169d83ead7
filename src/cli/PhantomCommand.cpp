// hepatica-cli phantom: a synthetic abdominal CT with its ground-truth liver.
#include <iostream>

#include <CLI/CLI.hpp>

#include "CliSupport.h"
#include "CliParse.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "phantom/AbdominalPhantom.h"
#include "phantom/PhantomScene.h"
#include "phantom/PhantomVessels.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica::cli {

namespace {
struct PhantomArgs {
  std::string ct, label, mesh, seedsOut, portalOut, hepaticOut, size = "384,384,120", spacing = "0.75,0.75,2.0";
  uint64_t seed = 1;
  double noise = 15.0;
  bool quiet = false;
};

PhantomOptions toOptions(const PhantomArgs& a) {
  PhantomOptions o;
  o.size = parseTriple<int>(a.size, "--size");
  o.spacing = parseTriple<double>(a.spacing, "--spacing");
  o.seed = a.seed;
  o.noiseSigma = a.noise;
  if (!a.mesh.empty()) o.liverMesh = io::readModel(a.mesh)->polyData();
  return o;
}

int runPhantom(const PhantomArgs& a) {
  PhantomOptions options = toOptions(a);
  StderrProgress progress("phantom", a.quiet);
  Phantom p = generatePhantom(options, progress.progress());
  io::WriteOptions w;
  if (!a.mesh.empty()) w.protectedInputs = {a.mesh};
  io::writeVolume(*p.ct, a.ct, w);
  io::writeSegmentation(*p.liverLabel, a.label, w);
  if (!a.portalOut.empty()) io::writeSegmentation(*phantomVesselLabel(p, phantom::VesselKind::Portal), a.portalOut, w);
  if (!a.hepaticOut.empty()) io::writeSegmentation(*phantomVesselLabel(p, phantom::VesselKind::Hepatic), a.hepaticOut, w);
  if (!a.seedsOut.empty()) io::writeMarkups(std::vector<vtkSmartPointer<MarkupsNode>>{phantomSeedsNode(p)}, a.seedsOut, w);
  std::cerr << "phantom: wrote " << a.ct << " and " << a.label << " (liver " << p.liverVolumeML << " ml)\n";
  return Success;
}
} // namespace

void addPhantomCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("phantom", "Generate a synthetic abdominal CT with its ground-truth liver label");
  auto a = std::make_shared<PhantomArgs>();
  cmd->add_option("--output-ct", a->ct, "CT volume to write (.nrrd, .nii.gz, .mha, ...)")->required();
  cmd->add_option("--output-label", a->label, "Liver label to write (.seg.nrrd or a labelmap volume)")->required();
  cmd->add_option("--size", a->size, "Voxels X,Y,Z")->capture_default_str();
  cmd->add_option("--spacing", a->spacing, "Voxel spacing SX,SY,SZ in mm")->capture_default_str();
  cmd->add_option("--liver-mesh", a->mesh, "Closed liver surface to voxelise instead of the procedural liver");
  cmd->add_option("--seed", a->seed, "Random seed (the output is deterministic for a seed)")->capture_default_str();
  cmd->add_option("--noise", a->noise, "Noise standard deviation in HU")->capture_default_str();
  cmd->add_option("--seeds-out", a->seedsOut, "Write two seed points inside the liver (.mrk.json or .csv)");
  cmd->add_option("--output-portal-veins", a->portalOut,
                  "Write the portal venous tree as a label (for `hepatica-cli resection --portal-veins`)");
  cmd->add_option("--output-hepatic-veins", a->hepaticOut,
                  "Write the hepatic venous tree as a label (for `hepatica-cli resection --hepatic-veins`)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("phantom", [&] { return runPhantom(*a); }); });
}

} // namespace hepatica::cli
