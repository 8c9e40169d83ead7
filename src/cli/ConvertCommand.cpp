// hepatica-cli convert IN OUT: between supported formats of the same kind.
#include <iostream>

#include <CLI/CLI.hpp>

#include "CliSupport.h"
#include "io/IOCommon.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica::cli {

namespace {
bool sameKind(io::FileKind in, io::FileKind out) {
  if (in == io::FileKind::DicomDirectory) in = io::FileKind::Volume;
  // A plain labelmap can become a .seg.nrrd and back.
  auto imageLike = [](io::FileKind k) { return k == io::FileKind::Volume || k == io::FileKind::Segmentation; };
  return in == out || (imageLike(in) && imageLike(out));
}

void convert(const std::string& in, const std::string& out) {
  const io::FileKind inKind = io::detectFileKind(in);
  const io::FileKind outKind = io::detectFileKind(out);
  if (inKind == io::FileKind::Unknown) throw io::IOError(in, "unsupported input file type");
  if (outKind == io::FileKind::Unknown || outKind == io::FileKind::DicomDirectory ||
      outKind == io::FileKind::SceneBundle)
    throw BadInputError(out + ": unsupported output file type");
  if (!sameKind(inKind, outKind))
    throw BadInputError("cannot convert " + io::toString(inKind) + " " + in + " to " + io::toString(outKind) + " " + out);
  io::WriteOptions options;
  options.protectedInputs = {in};
  switch (outKind) {
  case io::FileKind::Volume:
    if (inKind == io::FileKind::Segmentation) io::writeSegmentation(*io::readSegmentation(in), out, options);
    else io::writeVolume(*io::readVolume(in), out, options);
    break;
  case io::FileKind::Segmentation: io::writeSegmentation(*io::readSegmentation(in), out, options); break;
  case io::FileKind::Model: io::writeModel(*io::readModel(in), out, options); break;
  case io::FileKind::Markups: io::writeMarkups(io::readMarkups(in), out, options); break;
  default: break;
  }
}
} // namespace

void addConvertCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("convert", "Convert between supported formats of the same kind");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("input", *in, "Input file or DICOM folder")->required();
  cmd->add_option("output", *out, "Output file; the format follows the extension")->required();
  cmd->callback([=, &exitCode] {
    exitCode = runGuarded("convert", [&] {
      convert(*in, *out);
      std::cerr << "convert: wrote " << *out << "\n";
      return int(Success);
    });
  });
}

} // namespace hepatica::cli
