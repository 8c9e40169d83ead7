#pragma once
// The tsmcn liver meshes of ../shared/data (MeshCNN-style OBJ + .edges/.eseg),
// as the benches that read them need them: a scratch folder, the tarballs
// unpacked into it, and the livers in natural order.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

#include <stdlib.h> // mkdtemp

namespace hepatica::bench {

struct LiverFiles {
  std::string name, obj, edges, eseg;
};

/// A fresh folder under /tmp, removed with everything in it on destruction.
class TempFolder {
public:
  explicit TempFolder(const std::string& prefix) {
    std::string pattern = "/tmp/" + prefix + "-XXXXXX";
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder in /tmp");
    path_ = pattern;
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  ~TempFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

inline void untar(const std::filesystem::path& archive, const std::filesystem::path& into) {
  if (!std::filesystem::exists(archive)) throw std::runtime_error(archive.string() + ": missing");
  const std::string cmd = "tar xJf '" + archive.string() + "' -C '" + into.string() + "'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(archive.string() + ": tar xJf failed");
}

/// The LiTS OBJ and the edge labels of every liver, unpacked into `into`
/// (all_obj/, edges/, seg/).
inline void unpackTsmcnTarballs(const std::filesystem::path& data, const std::filesystem::path& into) {
  for (const char* t : {"lits_108_obj.tar.xz", "edges_all_200.tar.xz", "eseg_all_200.tar.xz"}) untar(data / t, into);
}

/// Sort key for names like "LiTS-10": LiTS-2 before LiTS-10, so that seeded
/// pair choices are reproducible and tables readable.
inline std::pair<std::string, int> naturalKey(const std::string& name) {
  const size_t dash = name.rfind('-');
  if (dash == std::string::npos) return {name, 0};
  return {name.substr(0, dash), std::atoi(name.c_str() + dash + 1)};
}

} // namespace hepatica::bench
