#pragma once
// Tests only: the demo case's phantom read from a cache instead of generated
// in every GUI test process (≈ 2.9 s each). The key holds the phantom options
// and the identity (path, size, time) of the core library that generates it,
// so a rebuilt generator is never served an old case. A case is written to a
// folder of its own and renamed into place: concurrent test processes never
// read a half-written one.
#include <unistd.h>
#include <dlfcn.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "phantom/AbdominalPhantom.h"
#include "scene/Scene.h" // before MainWindow.h, which needs it complete
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "shell/MainWindow.h"

namespace hepatica::test {

/// Names the cached case: the phantom options and the core library's path
/// (one case per build folder); empty when the case cannot be cached (a
/// liver mesh, or the library unknown).
inline std::string demoCaseName(const PhantomOptions& o, std::string* libraryPath = nullptr) {
  Dl_info library{};
  if (o.liverMesh || !dladdr(reinterpret_cast<void*>(&generatePhantom), &library) || !library.dli_fname) return {};
  if (libraryPath) *libraryPath = library.dli_fname;
  std::ostringstream key;
  key.precision(17);
  key << "size " << o.size[0] << ',' << o.size[1] << ',' << o.size[2] << " spacing " << o.spacing[0] << ','
      << o.spacing[1] << ',' << o.spacing[2] << " seed " << o.seed << " noise " << o.noiseSigma << ','
      << o.noiseCorrelationMM << " liver " << o.liverHU << ',' << o.liverInhomogeneityHU << " tumours " << o.tumourHU
      << ',' << o.tumourCount << " organs " << o.organMap << "\nlibrary " << library.dli_fname << '\n';
  return key.str();
}

/// The name plus the library's size and modification time: a rebuilt
/// library replaces the case instead of reading it.
inline std::string demoCaseKey(const PhantomOptions& o) {
  std::string library;
  std::string key = demoCaseName(o, &library);
  struct stat st {};
  if (key.empty() || ::stat(library.c_str(), &st) != 0) return {};
  return key + "built " + std::to_string(st.st_size) + ' ' + std::to_string(st.st_mtim.tv_sec) + '.' +
         std::to_string(st.st_mtim.tv_nsec) + '\n';
}

inline std::filesystem::path demoCaseCacheRoot() {
  return std::filesystem::temp_directory_path() / "hepatica-test-cache";
}

/// What the demo case shows (CT, liver label, seeds) from the cache under
/// `root`, or generated and then cached. The other fields stay empty.
inline Phantom cachedDemoPhantom(const PhantomOptions& o, const std::filesystem::path& root, Progress& progress,
                                 bool* fromCache = nullptr) {
  namespace fs = std::filesystem;
  if (fromCache) *fromCache = false;
  const std::string key = demoCaseKey(o);
  if (key.empty()) return generatePhantom(o, progress);
  const fs::path dir = root / ("demo-" + std::to_string(std::hash<std::string>()(demoCaseName(o))));
  auto readText = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  if (fs::is_directory(dir) && readText(dir / "key.txt") == key) {
    try {
      Phantom ph;
      ph.ct = io::readVolume((dir / "ct.nrrd").string());
      ph.ct->setName("Phantom CT");
      ph.liverLabel = io::readSegmentation((dir / "liver.seg.nrrd").string());
      ph.liverLabel->setName("Phantom liver (ground truth)");
      std::istringstream seeds(readText(dir / "seeds.txt"));
      for (Vec3 p; seeds >> p[0] >> p[1] >> p[2];) ph.seeds.push_back(p);
      if (readText(dir / "key.txt") == key) { // not replaced while it was read
        if (fromCache) *fromCache = true;
        return ph;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "demo case cache %s unreadable (%s): generating\n", dir.c_str(), e.what());
    }
  }
  Phantom ph = generatePhantom(o, progress);
  std::error_code ec;
  const fs::path partial = root / ("partial-" + std::to_string(::getpid()));
  try {
    fs::remove_all(partial, ec);
    fs::create_directories(partial);
    io::WriteOptions w;
    w.compress = false; // reading raw is the point
    io::writeVolume(*ph.ct, (partial / "ct.nrrd").string(), w);
    io::writeSegmentation(*ph.liverLabel, (partial / "liver.seg.nrrd").string(), w);
    std::ofstream seeds(partial / "seeds.txt");
    seeds.precision(17);
    for (const Vec3& p : ph.seeds) seeds << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    seeds.close();
    std::ofstream(partial / "key.txt") << key;
    fs::remove_all(dir, ec); // the case of an older library build
    fs::rename(partial, dir, ec); // fails harmlessly when another process got there first
  } catch (const std::exception& e) {
    std::fprintf(stderr, "demo case cache %s not written: %s\n", dir.c_str(), e.what());
  }
  fs::remove_all(partial, ec);
  return ph;
}

/// The GUI tests' mains call this: openDemoCase reads the cache
/// (HEPATICA_NO_DEMO_CACHE=1 generates, as the application does).
inline void installDemoCaseCache() {
  if (const char* off = std::getenv("HEPATICA_NO_DEMO_CACHE"); off && *off && *off != '0') return;
  MainWindow::setDemoCaseSource(
      [](Progress& progress) { return cachedDemoPhantom(PhantomOptions{}, demoCaseCacheRoot(), progress); });
}

} // namespace hepatica::test
