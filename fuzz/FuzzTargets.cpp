#include "FuzzTargets.h"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <vtkSmartPointer.h>

#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SceneBundle.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace fs = std::filesystem;

namespace hepatica::fuzz {

namespace {

// Keeps fuzzing inside libFuzzer's default 2 GB memory limit.
constexpr std::uint64_t kMaxBytes = std::uint64_t(64) << 20;

fs::path workDir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("hepatica-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string writeInput(const fs::path& file, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return file.string();
}

std::string inputFile(const Target& t, const std::uint8_t* data, std::size_t size) {
  return writeInput(workDir() / ("input" + t.extension), data, size);
}

template <class F> int guarded(F&& f) {
  try {
    f();
  } catch (const io::IOError&) {
    // expected for malformed input
  }
  return 0;
}

} // namespace

int fuzzReadVolume(const Target& t, const std::uint8_t* data, std::size_t size) {
  const std::string path = inputFile(t, data, size);
  io::VolumeReadOptions o;
  o.maxBytes = kMaxBytes;
  return guarded([&] { io::readVolume(path, o); });
}

int fuzzReadSegmentation(const Target& t, const std::uint8_t* data, std::size_t size) {
  const std::string path = inputFile(t, data, size);
  io::SegmentationReadOptions o;
  o.maxBytes = kMaxBytes;
  return guarded([&] { io::readSegmentation(path, o); });
}

int fuzzReadModel(const Target& t, const std::uint8_t* data, std::size_t size) {
  const std::string path = inputFile(t, data, size);
  return guarded([&] { io::readModel(path); });
}

int fuzzReadMarkups(const Target& t, const std::uint8_t* data, std::size_t size) {
  const std::string path = inputFile(t, data, size);
  return guarded([&] { io::readMarkups(path); });
}

int fuzzLoadSceneJson(const Target&, const std::uint8_t* data, std::size_t size) {
  const fs::path dir = workDir() / "scene";
  fs::create_directories(dir);
  writeInput(dir / "scene.json", data, size);
  auto scene = vtkSmartPointer<Scene>::New();
  return guarded([&] { io::loadScene(*scene, dir.string()); });
}

int fuzzLoadSceneZip(const Target& t, const std::uint8_t* data, std::size_t size) {
  const std::string path = inputFile(t, data, size);
  auto scene = vtkSmartPointer<Scene>::New();
  return guarded([&] { io::loadScene(*scene, path); });
}

const std::vector<Target>& targets() {
  static const std::vector<Target> t{
      {"nrrd", ".nrrd", fuzzReadVolume},       {"nifti", ".nii", fuzzReadVolume},
      {"mha", ".mha", fuzzReadVolume},         {"segnrrd", ".seg.nrrd", fuzzReadSegmentation},
      {"vtk", ".vtk", fuzzReadModel},          {"vtp", ".vtp", fuzzReadModel},
      {"stl", ".stl", fuzzReadModel},          {"obj", ".obj", fuzzReadModel},
      {"ply", ".ply", fuzzReadModel},          {"mrkjson", ".mrk.json", fuzzReadMarkups},
      {"csv", ".csv", fuzzReadMarkups},        {"scenejson", ".json", fuzzLoadSceneJson},
      {"scenezip", ".zip", fuzzLoadSceneZip},
  };
  return t;
}

const Target* findTarget(const std::string& name) {
  for (auto& t : targets())
    if (t.name == name) return &t;
  return nullptr;
}

} // namespace hepatica::fuzz
